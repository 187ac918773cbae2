# ablation (Table 4): AVV TV only — verify the candidate from wherever it was detected.
# yaml-language-server: $schema=./tree-file.schema.json
name: sapnav-tv
extends: sapnav
description: "ablation: AVV TV only"
services:
  qssr: {segmentation: true, snapshots: true, field: true}
  avv: {se: false, vs: false, tv: true}
  at: {scene: {qssr: null}, instance: {qssr: null}}
subtrees:
  sufficient: null
