"""The embedded simulator: seeded house generator, house files, renderer, discrete dynamics,
episodes and geodesic distances.
"""
