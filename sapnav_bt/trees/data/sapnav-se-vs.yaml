# ablation: AVV SE+VS
# One file for all four granularities: `when` nodes add the QSSR leaves at room/region.
# Schema: sapnav_bt/trees/data/tree-file.schema.json (sapnav tree schema).
# yaml-language-server: $schema=./tree-file.schema.json
name: sapnav-se-vs
description: "ablation: AVV SE+VS"
granularities: [scene, room, region, instance]
services:
  qssr: {segmentation: true, snapshots: true, field: true}
  avv: {se: true, vs: true, tv: false}
  at:                         # no spatial constraint at these levels: no QSSR
    scene: {qssr: null}
    instance: {qssr: null}
subtrees:
  initial_panorama:            # 12 x 30 deg turns, once per episode
    decorator:
      type: OneShot
      name: InitialPanorama (once)
      params: {policy: on_successful_completion}
      child: {leaf: {type: InitialPanorama, params: {turns: 12}}}
  sufficient:                  # SE, else VS (reposition x3)
    selector:
      name: Sufficient?
      memory: true
      children:
        - leaf: {type: SufficiencyCheck}
        - leaf: {type: RepositionRetry}
  check_candidate:             # memory: a reposition resumes where it was
    sequence:
      name: CheckCandidate
      memory: true
      children:
        - leaf: {type: DetectCandidate, params: {min_score: {config: avv.min_candidate_score}}}
        - when: {granularity: [room, region], node: {leaf: {type: SpatialQuery}}}
        - subtree: sufficient
        - leaf: {type: AcceptCandidate}
        - leaf: {type: GoToAccepted, name: GoToAccepted (first step)}
  find_object:                 # priorities re-evaluated every tick
    selector:
      name: Act
      memory: false
      children:
        - leaf: {type: StepBudget}
        - when: {granularity: [room, region], node: {leaf: {type: RoomSnapshot}}}
        - leaf: {type: GoToAccepted}
        - subtree: check_candidate
        - when:
            granularity: [room, region]
            node:
              leaf:
                type: GoToCandidateRoom
                params: {query: {ref: SpatialQuery}}  # the SpatialQuery above
        - leaf: {type: Explore}
        - leaf: {type: GiveUp}
root:
  sequence:
    name: "sapnav-se-vs[{granularity}]"
    memory: false             # Perceive runs every tick
    children:
      - leaf: {type: Perceive}
      - subtree: initial_panorama
      - subtree: find_object
