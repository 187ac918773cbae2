# ablation (Table 3): QSSR S3 only — the sub-room field types the candidate; no rooms,
# no snapshots.
# yaml-language-server: $schema=./tree-file.schema.json
name: sapnav-s3
extends: sapnav
description: "ablation: QSSR S3 only"
services:
  qssr: {segmentation: false, snapshots: false, field: true}
  avv: {se: true, vs: true, tv: true}
  at: {scene: {qssr: null}, instance: {qssr: null}}
subtrees:
  room_snapshot: null
