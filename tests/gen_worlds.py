"""Tiny hand-made worlds for the generator's tests."""
from symbolic_fiser.world import Obj, World

LOC_ABIL = {
    "floor": ("has-ontop", "dustyable", "stainable"),
    "table": ("has-ontop", "dustyable", "stainable"),
    "bed": ("has-ontop", "dustyable", "stainable"),
    "shelf": ("has-ontop", "dustyable", "stainable"),
    "cabinet": ("has-inside", "openable", "dustyable", "stainable"),
}


def loc(name, **states):
    sub = "inside" if "has-inside" in LOC_ABIL[name] else "ontop"
    st = {"dusty": False, "stained": False}
    if "openable" in LOC_ABIL[name]:
        st = {"open": False, **st}
    st.update(states)
    return Obj(name, "LOCATION", sub, name, LOC_ABIL[name], None, None, st)


def box(name, where, rel="ontop", open_=False, color="red", size="large"):
    return Obj(name, "RECEPTACLE", "box", "box", ("has-inside", "openable", "dustyable", "has-size", "has-color"),
               rel, where, {"open": open_, "dusty": False, "color": color, "size": size})


def thing(name, type_, where, rel="ontop", subclass="paper_product", dusty=False):
    return Obj(name, "THING", subclass, type_, ("dustyable",), rel, where, {"dusty": dusty})


def world(*objs, at="floor"):
    return World({o.name: o for o in objs}, human_at=at, human_holding=None)


def books_world():
    """book#0, book#1 on the bed, book#2 in the closed cabinet; box#0 (closed) on the table, box#1 on the shelf."""
    return world(loc("floor"), loc("table"), loc("bed"), loc("shelf"), loc("cabinet"),
                 box("box#0", "table"), box("box#1", "shelf", color="blue"),
                 thing("book#0", "book", "bed"), thing("book#1", "book", "bed", dusty=True),
                 thing("book#2", "book", "cabinet", rel="inside"),
                 thing("notebook#0", "notebook", "table"))
