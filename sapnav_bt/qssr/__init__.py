"""Queryable Spatial-Semantic Representation: online room segmentation (S1), active room perception
(S2), the sub-room field (S3) and spatial queries.
"""
