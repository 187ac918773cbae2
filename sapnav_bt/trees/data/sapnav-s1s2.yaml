# ablation (Table 3): QSSR S1+S2 — rooms and snapshots, no sub-room field.
# yaml-language-server: $schema=./tree-file.schema.json
name: sapnav-s1s2
extends: sapnav
description: "ablation: QSSR S1+S2"
services:
  qssr: {segmentation: true, snapshots: true, field: false}
  avv: {se: true, vs: true, tv: true}
  at: {scene: {qssr: null}, instance: {qssr: null}}
