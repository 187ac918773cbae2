# SAP-Nav: QSSR (S1+S2+S3) and AVV (SE+VS+TV) — the one source of the SAP-Nav tree.
# One file for all four granularities: `when` nodes add the QSSR parts at room/region.
# The paper's ablations (sapnav-*.yaml) extend this file and replace the subtrees they change.
# Schema: sapnav_bt/trees/data/tree-file.schema.json (sapnav tree schema).
# yaml-language-server: $schema=./tree-file.schema.json
name: sapnav
description: "SAP-Nav: QSSR (S1+S2+S3) and AVV (SE+VS+TV)"
granularities: [scene, room, region, instance]
services:
  qssr: {segmentation: true, snapshots: true, field: true}
  avv: {se: true, vs: true, tv: true}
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
  room_snapshot:               # S2: first-entry and expansion snapshots
    leaf: {type: RoomSnapshot}
  spatial_query:               # QSSR: room type / region VQA; a "no" is blacklisted
    selector:
      name: SpatialQuery?
      memory: false
      children:
        - leaf: {type: SpatialQuery}
        - leaf: {type: Blacklist, name: Blacklist (spatial)}
  go_to_candidate_room:        # a candidate of unknown room: go closer so QSSR learns it
    leaf: {type: GoToCandidateRoom}
  reconsider_suspended:        # nothing left to explore: the least sure spatial "no" gets a try
    leaf: {type: ReconsiderSuspended}
  sufficient:                  # SE; else up to 3 repositions (VS); else the best-s view
    selector:
      name: Sufficient?
      memory: true
      children:
        - leaf: {type: SufficiencyCheck}
        - decorator:
            type: RepositionAttempts
            params: {attempts: {config: avv.max_repositions}}
            child:
              sequence:
                name: Reposition → SufficiencyCheck
                memory: true
                children:
                  - leaf: {type: Reposition}
                  - leaf: {type: SufficiencyCheck, name: SufficiencyCheck at v*}
        - leaf: {type: UseBestView}
  verify:                      # TV: category and attributes
    leaf: {type: Verify}
  decide:                      # accept and approach, or remember the rejection
    selector:
      name: Decide
      memory: true
      children:
        - sequence:
            name: Accept
            memory: true
            children:
              - subtree: verify
              - leaf: {type: GoToAccepted, name: Approach}
        - leaf: {type: Blacklist}
  check_candidate:             # memory: a reposition resumes where it was
    sequence:
      name: CheckCandidate
      memory: true
      children:
        - leaf: {type: DetectCandidate, params: {min_score: {config: avv.min_candidate_score}}}
        - when: {granularity: [room, region], node: {subtree: spatial_query}}
        - slot: candidate_checks  # your checks of the candidate (SUCCESS = keep it)
        - subtree: sufficient
        - subtree: decide
  find_object:                 # priorities re-evaluated every tick
    selector:
      name: Act
      memory: false
      children:
        - leaf: {type: StepBudget}
        - when: {granularity: [room, region], node: {subtree: room_snapshot}}
        - leaf: {type: GoToAccepted}
        - subtree: check_candidate
        - when: {granularity: [room, region], node: {subtree: go_to_candidate_room}}
        - slot: before_explore  # your behaviours go here (build_tree(..., slots={...}))
        - leaf: {type: Explore}
        - when: {granularity: [room, region], node: {subtree: reconsider_suspended}}
        - leaf: {type: GiveUp}
root:
  sequence:
    name: "{tree}[{granularity}]"
    memory: false             # Perceive runs every tick
    children:
      - leaf: {type: Perceive}
      - subtree: initial_panorama
      - subtree: find_object
