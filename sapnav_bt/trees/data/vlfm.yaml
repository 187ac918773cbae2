# VLFM-style passive baseline: detect the goal category, approach it, stop.
# The granularity only shapes the value map's prompt; room, region and attribute
# constraints are ignored — that is the point of the baseline.
# yaml-language-server: $schema=./tree-file.schema.json
name: vlfm
description: "VLFM-style passive baseline: detect, approach, stop"
granularities: [scene, room, region, instance]
services: {qssr: null, avv: null}
subtrees:
  initial_panorama:
    decorator:
      type: OneShot
      name: InitialPanorama (once)
      params: {policy: on_successful_completion}
      child: {leaf: {type: InitialPanorama, params: {turns: 12}}}
  go_to_candidate:
    sequence:
      name: GoToCandidate
      memory: false
      children:
        # VLFM's own threshold for its open-vocabulary detector (0.4), from the config
        - leaf: {type: DetectCandidate, params: {min_score: {config: baselines.vlfm_min_detection_score}}}
        - leaf: {type: Approach, params: {key: candidate}}
root:
  sequence:
    name: "VLFM[{granularity}]"
    memory: false
    children:
      - leaf: {type: Perceive}
      - subtree: initial_panorama
      - selector:
          name: Act
          memory: false
          children:
            - leaf: {type: StepBudget}
            - subtree: go_to_candidate
            - slot: before_explore  # your behaviours go here (build_tree(..., slots={...}))
            - leaf: {type: Explore}
            - leaf: {type: GiveUp}
