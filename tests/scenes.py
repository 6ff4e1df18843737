"""Tiny hand-made scenes for tests."""
from symbolic_fiser.demo.scene import all_locations, receptacle, thing
from symbolic_fiser.world import world_from_dict


def tiny_world(**extra):
    """cabinet (closed) holds a closed box#0 with the pencil, and the apple; notebooks on the bed and the sofa;
    box#1 (open) on the floor; the refrigerator is open."""
    objs = all_locations(cabinet={"open": False}, refrigerator={"open": True})
    objs.update({
        "box#0": receptacle("box", "cabinet", "inside"),
        "box#1": receptacle("box", "floor", open=True),
        "pencil#0": thing("TOOL", "writing_tool", "pencil", "box#0", "inside"),
        "apple#0": thing("FOOD", "fruit", "apple", "cabinet", "inside"),
        "notebook#0": thing("THING", "paper_product", "notebook", "sofa"),
        "notebook#1": thing("THING", "paper_product", "notebook", "bed"),
        "milk#0": thing("FOOD", "drink", "milk", "refrigerator", "inside"),
        "pen#0": thing("TOOL", "writing_tool", "pen", "box#1", "inside"),
    })
    objs.update(extra)
    return world_from_dict(objs)
