# ablation (Table 4): AVV VS+TV — one reposition to v* (no sufficiency check), then verify.
# yaml-language-server: $schema=./tree-file.schema.json
name: sapnav-vs-tv
extends: sapnav
description: "ablation: AVV VS+TV"
services:
  qssr: {segmentation: true, snapshots: true, field: true}
  avv: {se: false, vs: true, tv: true}
  at: {scene: {qssr: null}, instance: {qssr: null}}
subtrees:
  sufficient:
    selector:
      name: Sufficient?
      memory: true
      children:
        - decorator:
            type: RepositionAttempts
            params: {attempts: 1}
            child:
              sequence:
                name: Reposition → UseCurrentView
                memory: true
                children:
                  - leaf: {type: Reposition}
                  - leaf: {type: UseCurrentView}
        - leaf: {type: UseBestView}
