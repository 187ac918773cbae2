# ablation (Table 3): no QSSR — no spatial query, no room snapshots.
# yaml-language-server: $schema=./tree-file.schema.json
name: sapnav-no-qssr
extends: sapnav
description: "ablation: no QSSR (no spatial query)"
services:
  qssr: null
  avv: {se: true, vs: true, tv: true}
subtrees:
  room_snapshot: null
  spatial_query: null
  go_to_candidate_room: null
  reconsider_suspended: null
