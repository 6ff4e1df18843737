"""The asking robot's pieces: its belief over what was meant (`belief`) and the value of asking or acting (`value`)."""
