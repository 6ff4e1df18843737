"""Actions: the human's (typed, apply/undo) and the robot's (text, simulator)."""
