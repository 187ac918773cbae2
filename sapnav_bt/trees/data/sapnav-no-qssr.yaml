# ablation: no QSSR (no spatial query)
# One file for all four granularities (no QSSR, so no `when` nodes).
# Schema: sapnav_bt/trees/data/tree-file.schema.json (sapnav tree schema).
# yaml-language-server: $schema=./tree-file.schema.json
name: sapnav-no-qssr
description: "ablation: no QSSR (no spatial query)"
granularities: [scene, room, region, instance]
services:
  qssr: null
  avv: {se: true, vs: true, tv: true}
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
        - subtree: sufficient
        - leaf: {type: Verify}
        - leaf: {type: GoToAccepted, name: GoToAccepted (first step)}
  find_object:                 # priorities re-evaluated every tick
    selector:
      name: Act
      memory: false
      children:
        - leaf: {type: StepBudget}
        - leaf: {type: GoToAccepted}
        - subtree: check_candidate
        - leaf: {type: Explore}
        - leaf: {type: GiveUp}
root:
  sequence:
    name: "sapnav-no-qssr[{granularity}]"
    memory: false             # Perceive runs every tick
    children:
      - leaf: {type: Perceive}
      - subtree: initial_panorama
      - subtree: find_object
