"""sapnav-bt: hierarchical open-vocabulary object navigation as explicit behaviour trees.

The package implements SAP-Nav (frontier exploration with a vision-language value map, a
Queryable Spatial-Semantic Representation and Active Viewpoint Verification) with a py_trees
navigation loop, and ships an embedded simulator so the whole method runs without Habitat.
"""

__version__ = "0.1.0"
