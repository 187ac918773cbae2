# ablation (Table 4): AVV SE+VS — sufficiency and repositioning, then accept unverified.
# yaml-language-server: $schema=./tree-file.schema.json
name: sapnav-se-vs
extends: sapnav
description: "ablation: AVV SE+VS"
services:
  qssr: {segmentation: true, snapshots: true, field: true}
  avv: {se: true, vs: true, tv: false}
  at: {scene: {qssr: null}, instance: {qssr: null}}
subtrees:
  verify: {leaf: {type: AcceptCandidate}}
