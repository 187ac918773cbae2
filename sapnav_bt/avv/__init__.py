"""Active Viewpoint Verification: sufficiency evaluation, viewpoint selection with 2.5D ray-cast
visibility, target verification and the blacklist.
"""
