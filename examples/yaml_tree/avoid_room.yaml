# SAP-Nav with the example leaf AvoidRoomType (examples/custom_tree.py) in its
# `candidate_checks` slot: candidates that QSSR places in a bathroom are refused.
# The tree is SAP-Nav itself (extends: sapnav); only the slot is filled, so this file builds
# the same tree as `NavAgent("sapnav", ..., slots={"candidate_checks": AvoidRoomType()})`.
# AvoidRoomType is not built in: import examples/custom_tree.py (it calls register_leaf)
# or publish it through the `sapnav_bt.leaves` entry point before loading this file.
name: avoid-room-yaml
extends: sapnav
description: "SAP-Nav that refuses candidates in a bathroom (tree file)"
granularities: [room, region]   # AvoidRoomType needs QSSR, which SAP-Nav has at these levels
slots:
  candidate_checks: {leaf: {type: AvoidRoomType, params: {room: bathroom}}}
