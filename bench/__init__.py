"""The bench: plant (physics world, liquid, sensors), clock and loop, recorder, reports and the
CLI.

It composes every other package of the project and nothing imports it back (see
docs/architecture.md).
"""
