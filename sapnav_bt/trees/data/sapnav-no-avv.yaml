# ablation (Table 4): no AVV — the first spatially consistent candidate is accepted.
# yaml-language-server: $schema=./tree-file.schema.json
name: sapnav-no-avv
extends: sapnav
description: "ablation: no AVV"
services:
  qssr: {segmentation: true, snapshots: true, field: true}
  avv: {se: false, vs: false, tv: false}
  at: {scene: {qssr: null}, instance: {qssr: null}}
subtrees:
  sufficient: null
  verify: {leaf: {type: AcceptCandidate}}
