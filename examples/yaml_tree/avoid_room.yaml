# SAP-Nav's loop with the example leaf AvoidRoomType (examples/custom_tree.py) in the
# candidate check: candidates that QSSR places in a bathroom are refused.
# AvoidRoomType is not built in: import examples/custom_tree.py (it calls register_leaf)
# or publish it through the `sapnav_bt.leaves` entry point before loading this file.
name: avoid-room-yaml
description: "SAP-Nav that refuses candidates in a bathroom (tree file)"
granularities: [scene, room, region, instance]
services:
  qssr: {segmentation: true, snapshots: true, field: true}
  avv: {se: true, vs: false, tv: true}
subtrees:
  initial_panorama:
    decorator:
      type: OneShot
      name: InitialPanorama (once)
      params: {policy: on_successful_completion}
      child: {leaf: {type: InitialPanorama, params: {turns: 12}}}
  check_candidate:
    sequence:
      name: CheckCandidate
      memory: true
      children:
        - leaf: {type: DetectCandidate, params: {min_score: {config: avv.min_candidate_score}}}
        - leaf: {type: AvoidRoomType, params: {room: bathroom}}
        - leaf: {type: SufficiencyCheck}
        - leaf: {type: Verify}
        - leaf: {type: GoToAccepted, name: GoToAccepted (first step)}
root:
  sequence:
    name: "AvoidRoom[{granularity}]"
    memory: false
    children:
      - leaf: {type: Perceive}
      - subtree: initial_panorama
      - selector:
          name: Act
          memory: false
          children:
            - leaf: {type: StepBudget}
            - leaf: {type: RoomSnapshot}
            - leaf: {type: GoToAccepted}
            - subtree: check_candidate
            - leaf: {type: Explore}
            - leaf: {type: GiveUp}
