"""The ``sapnav`` command.

Subcommands:
  sapnav sim gen --seed N --out DIR          generate a house file and its top-down plan
  sapnav sim show HOUSE [--pose x,y,yaw] --out DIR
                                             plan + first-person RGB / depth / instance PNGs
  sapnav episodes gen --houses ... --per-level N --out FILE
                                             episodes at the four granularities
  sapnav run [--house SEED|FILE] [--granularity L] [--instruction TEXT] [--tree NAME] ...
                                             one episode of a tree in the embedded simulator
  sapnav run --mission FILE [--tree NAME]    multi-goal missions (per-subtask results, SeqSR@K)
  sapnav bench --suite NAME|--episodes FILE --variants A,B --out DIR [--resume] ...
                                             tree variants side by side over a suite
  sapnav tree list | show NAME|FILE.yaml [--granularity L] [--format F] [--out FILE] | schema
                                             registered trees, one tree drawn, the file schema
  sapnav robot --rosbridge ws://HOST:9090 --instruction TEXT [--robot-profile FILE] ...
                                             one episode on a ROS 2 robot (docs/robot.md)
  sapnav replay BAG --instruction TEXT [--robot-profile FILE] [--record FILE.rrd]
                                             the agent open loop over a ROS 2 bag
  sapnav sim serve --rosbridge PORT [--house SEED|FILE] ...
                                             the simulator as a rosbridge robot (the test robot)

The CLI decides what the user sees: it prints results; the package itself only logs.
"""

from __future__ import annotations

import argparse
import logging
import math
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

from .core.errors import SapNavError

log = logging.getLogger("sapnav_bt.cli")


def _parse_pose(text: str) -> tuple[float, float, float]:
    try:
        parts = [float(p) for p in text.split(",")]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected x,y,yaw (numbers), got {text!r}") from exc
    if len(parts) not in (2, 3) or not all(math.isfinite(p) for p in parts):
        raise argparse.ArgumentTypeError(
            f"expected x,y[,yaw] (2 or 3 finite numbers), got {text!r}"
        )
    return (parts[0], parts[1], parts[2] if len(parts) == 3 else 0.0)


def _house_arg(text: str) -> tuple[int | None, str | None]:
    """A house given as a seed (``12``, ``seed:12``) or a file path."""
    t = text.strip()
    if t.startswith("seed:"):
        t = t[5:]
    if t.lstrip("-").isdigit():
        return int(t), None
    return None, text


def _load_house(text: str, furnishing: str = "dense"):  # type: ignore[no-untyped-def]
    from .sim.generator import GeneratorConfig, generate_house
    from .sim.house import load_house

    seed, path = _house_arg(text)
    if seed is not None:
        return generate_house(seed, GeneratorConfig(furnishing=furnishing)), seed, None
    assert path is not None
    return load_house(path), None, path


def _expand_houses(items: Sequence[str]) -> list[str]:
    """Expand ``0-9`` ranges of seeds; keep file paths as they are."""
    out: list[str] = []
    for item in items:
        for part in item.split(","):
            part = part.strip()
            if not part:
                continue
            a, sep, b = part.partition("-")
            if sep and a.isdigit() and b.isdigit():
                out.extend(str(i) for i in range(int(a), int(b) + 1))
            else:
                out.append(part)
    return out


def cmd_sim_gen(args: argparse.Namespace) -> int:
    """Generate a house and write its file and top-down plan."""
    from .sim.generator import GeneratorConfig, generate_house
    from .sim.house import save_house
    from .sim.raster import rasterize
    from .sim.topdown import draw_topdown, save_png

    out = Path(args.out)
    house = generate_house(args.seed, GeneratorConfig(furnishing=args.furnishing))
    path = save_house(house, out / f"house-{args.seed}.{args.format}")
    png = save_png(out / f"house-{args.seed}.png", draw_topdown(rasterize(house)))
    types = ", ".join(f"{r.id}:{'+'.join(r.types)}" for r in house.rooms)
    print(
        f"house {house.name}: {len(house.rooms)} rooms, {house.floor_area_m2:.0f} m², "
        f"{len(house.doors)} doors, {len(house.objects)} objects"
    )
    print(f"rooms: {types}")
    print(f"wrote {path}")
    print(f"wrote {png}")
    return 0


def cmd_sim_show(args: argparse.Namespace) -> int:
    """Draw a house's plan and what the camera sees from a pose."""
    from .core.config import SapNavConfig
    from .core.types import Pose
    from .sim.navgrid import NavGrid
    from .sim.raster import rasterize
    from .sim.topdown import draw_topdown, render_views, save_png

    cfg = SapNavConfig.from_yaml(args.config) if args.config else SapNavConfig()
    house, _, _ = _load_house(args.house, cfg.sim.furnishing)
    if args.list:
        from .sim.describe import describe_house

        print(describe_house(house))
        return 0
    if args.out is None:
        raise SapNavError("sim show: give --out DIR for the pictures (or --list)")
    raster = rasterize(house, cfg.sim.resolution)
    if args.pose is not None:
        x, y, yaw = args.pose
    else:
        nav = NavGrid.from_raster(raster, cfg.agent.radius)
        room = max(house.rooms, key=lambda r: r.area_m2)
        bx0, by0, bx1, by1 = room.bounds
        spot = nav.nearest_navigable((bx0 + bx1) / 2, (by0 + by1) / 2, max_dist=5.0)
        if spot is None:
            raise SapNavError("no navigable point found near the largest room; pass --pose")
        x, y, yaw = spot[0], spot[1], 0.0
    pose = Pose(x=x, y=y, yaw=yaw)
    out = Path(args.out)
    written = [save_png(out / "plan.png", draw_topdown(raster, agent=pose))]
    for name, img in render_views(raster, cfg.camera, pose).items():
        written.append(save_png(out / f"{name}.png", img))
    print(f"pose x={pose.x:.2f} y={pose.y:.2f} yaw={math.degrees(pose.yaw):.0f}°")
    for p in written:
        print(f"wrote {p}")
    return 0


def cmd_episodes_gen(args: argparse.Namespace) -> int:
    """Generate episodes for several houses into one file."""
    from tqdm import tqdm

    from .core.types import HouseRef
    from .perception.parser import RuleBasedParser
    from .sim.episodes import generate_episodes, save_episodes

    parse = RuleBasedParser().parse  # every instruction is read back before it is written
    houses = _expand_houses(args.houses)
    if not houses:
        raise SapNavError("--houses: give at least one seed, seed range (0-9) or house file")
    episodes = []
    for item in tqdm(houses, desc="houses", unit="house", disable=args.quiet):
        house, seed, path = _load_house(item)
        ref = HouseRef(seed=seed) if seed is not None else HouseRef(path=str(path))
        episodes.extend(
            generate_episodes(house, args.per_level, seed=args.seed, house_ref=ref, parser=parse)
        )
    out = save_episodes(episodes, args.out)
    counts: dict[str, int] = {}
    for e in episodes:
        counts[e.granularity.value] = counts.get(e.granularity.value, 0) + 1
    print(
        f"wrote {len(episodes)} episodes to {out}: "
        + ", ".join(f"{k} {v}" for k, v in counts.items())
    )
    return 0


def cmd_missions_gen(args: argparse.Namespace) -> int:
    """Generate multi-goal missions (LangMap-style 5-subtask sequences) into one file."""
    from .core.types import HouseRef
    from .eval.missions import generate_missions, save_missions

    houses = _expand_houses(args.houses)
    if not houses:
        raise SapNavError("--houses: give at least one seed, seed range (0-9) or house file")
    if args.per_mission < 1 or args.per_house < 1:
        raise SapNavError("--per-mission and --per-house must be >= 1")
    missions = []
    for item in houses:
        house, seed, path = _load_house(item)
        ref = HouseRef(seed=seed) if seed is not None else HouseRef(path=str(path))
        missions.extend(
            generate_missions(
                house, args.per_house, seed=args.seed, length=args.per_mission, house_ref=ref
            )
        )
    out = save_missions(missions, args.out)
    print(
        f"wrote {len(missions)} mission(s) of {args.per_mission} subtasks to {out} "
        f"(run them: sapnav run --mission {out})"
    )
    return 0


def _run_missions(args: argparse.Namespace, cfg: object) -> int:
    """``sapnav run --mission FILE``: every mission of the file, per-subtask results, SeqSR."""
    from .core.config import SapNavConfig
    from .eval.missions import load_missions, mission_metrics, run_mission
    from .perception.sim.factory import make_sim_suite
    from .sim.env import SimEnv
    from .trees.agent import NavAgent

    assert isinstance(cfg, SapNavConfig)
    missions = load_missions(args.mission)
    env = SimEnv(cfg)
    results = []
    for mission in missions:
        agent = NavAgent(
            args.tree,
            make_sim_suite(args.profile),
            env.intrinsics,
            cfg,
            env.camera_height,
            env.depth_range,
        )
        print(f"mission {mission.mission_id}: {len(mission.subtasks)} subtasks")
        with agent:
            result = run_mission(env, agent, mission, keep_world=True, config=cfg)
        for row in result.rows():
            print(
                f"  [{row['subtask'] + 1}] {row['granularity']:<8} "
                f"{'success' if row['success'] else 'failure'}  SPL {row['spl']:.3f}  "
                f"steps {row['steps']}  {row['instruction']!r} ({row['failure_cause']})"
            )
        results.append(result)
    metrics = mission_metrics(results)
    seq = "  ".join(
        f"SeqSR@{k} {metrics[f'SeqSR@{k}']:.3f}" for k in range(1, len(metrics["per_subtask"]) + 1)
    )
    print(f"missions: {metrics['missions']}   SR: {metrics['SR']:.3f}   SPL: {metrics['SPL']:.3f}")
    print(seq)
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    """Run one episode of a tree in the embedded simulator and print its metrics."""
    from .core.config import SapNavConfig
    from .core.types import Granularity, HouseRef, Pose
    from .perception.parser import RuleBasedParser
    from .sim.env import SimEnv
    from .sim.episodes import episode_for_goal, generate_episodes

    _resolve_tree(args)
    cfg = _with_perception_flags(
        SapNavConfig.from_yaml(args.config) if args.config else SapNavConfig(), args
    )
    if not args.record and (
        args.record_jpeg_quality is not None or args.record_map_every is not None
    ):
        raise SapNavError("--record-jpeg-quality and --record-map-every need --record FILE.rrd")
    if getattr(args, "mission", None):
        return _run_missions(args, cfg)
    replay = _replay_episode(args, cfg)
    if replay is not None:
        cfg, episode = replay
        env = SimEnv(cfg)
        return _run_one(args, cfg, env, episode)
    if getattr(args, "episodes", None) or getattr(args, "suite", None):
        raise SapNavError("--episodes / --suite select an episode only with --episode-id ID")
    house, seed, path = _load_house(args.house, cfg.sim.furnishing)
    ref = HouseRef(seed=seed) if seed is not None else HouseRef(path=str(path))
    if args.instruction:
        parser = RuleBasedParser()
        goal = parser.parse(args.instruction)  # reference parse for the metrics
        start = Pose(x=args.start[0], y=args.start[1], yaw=args.start[2]) if args.start else None
        try:
            episode = episode_for_goal(
                house,
                args.instruction,
                goal,
                seed=args.seed,
                house_ref=ref,
                config=cfg,
                start=start,
                parser=parser.parse,
            )
        except ValueError as exc:
            raise SapNavError(str(exc)) from exc
    else:
        level = Granularity(args.granularity)
        episodes = generate_episodes(
            house,
            1,
            seed=args.seed,
            house_ref=ref,
            config=cfg,
            levels=(level,),
            parser=RuleBasedParser().parse,
        )
        if not episodes:
            raise SapNavError(
                f"house {house.name} has no {level.value}-level episode; "
                "try another --house or --granularity"
            )
        episode = episodes[0]
    env = SimEnv(cfg, house_loader=lambda _ref: house)
    return _run_one(args, cfg, env, episode)


def _with_perception_flags(cfg: Any, args: argparse.Namespace) -> Any:
    """The config with ``--perception``, ``--vlm-url`` and ``--vlm-model`` applied, checked
    now (a bad endpoint setting fails before any episode runs)."""
    from .core.config import PerceptionConfig

    backend = getattr(args, "perception", None) or cfg.perception.backend
    openai = dict(cfg.perception.openai)
    if getattr(args, "vlm_url", None):
        openai["base_url"] = args.vlm_url
    if getattr(args, "vlm_model", None):
        openai["model"] = args.vlm_model
    flags = bool(getattr(args, "vlm_url", None) or getattr(args, "vlm_model", None))
    if flags and backend == "sim":
        raise SapNavError("--vlm-url / --vlm-model need --perception openai (or hf)")
    if backend == "hf" and not cfg.perception.hf:
        raise SapNavError(
            "--perception hf: the config names no real model; add perception.hf "
            "(detector, masker, scene_encoder, image_text) to the --config file "
            "(docs/real-models.md)"
        )
    cfg = cfg.model_copy(
        update={
            "perception": PerceptionConfig(backend=backend, openai=openai, hf=cfg.perception.hf)
        }
    )
    if backend == "openai" or (backend == "hf" and openai):
        from pydantic import ValidationError

        from .perception.openai import OpenAIConfig

        try:
            OpenAIConfig.model_validate(openai)
        except ValidationError as exc:
            from .core.errors import format_pydantic_error

            raise SapNavError(
                f"perception.openai (config or --vlm-url / --vlm-model): "
                f"{format_pydantic_error(exc)}"
            ) from None
    return cfg


def _replay_episode(args: argparse.Namespace, cfg: Any) -> tuple[Any, Any] | None:
    """``--episode-id`` with ``--episodes FILE`` or ``--suite NAME``: that episode, and the
    config it ran with (a suite's camera and budget), so the run repeats the bench record."""
    eid = getattr(args, "episode_id", None)
    if eid is None:
        return None
    if bool(args.episodes) == bool(args.suite):
        raise SapNavError("--episode-id needs exactly one of --episodes FILE or --suite NAME")
    if args.suite:
        from .eval.suites import get_suite, suite_episodes

        suite = get_suite(args.suite)
        episodes = suite_episodes(suite, None, cfg)  # as `sapnav bench --suite` makes them
        cfg = suite.config(cfg)
        where = f"suite {args.suite!r}"
    else:
        from .eval.suites import episodes_from_file

        episodes = episodes_from_file(args.episodes)
        where = str(args.episodes)
    by_id = {e.episode_id: e for e in episodes}
    if eid not in by_id:
        import difflib

        near = difflib.get_close_matches(eid, list(by_id), n=5, cutoff=0.5)
        hint = f"; did you mean {', '.join(near)}?" if near else f" ({len(by_id)} episodes)"
        raise SapNavError(f"--episode-id: no episode {eid!r} in {where}{hint}")
    return cfg, by_id[eid]


def _run_one(args: argparse.Namespace, cfg: Any, env: Any, episode: Any) -> int:
    """Run ``episode`` with the chosen tree, print its metrics, record / draw it if asked."""
    from .eval.runner import run_episode
    from .perception.factory import make_perception
    from .trees.agent import NavAgent

    suite = make_perception(cfg, args.profile)
    agent = NavAgent(args.tree, suite, env.intrinsics, cfg, env.camera_height, env.depth_range)
    recorder = None
    if args.record:
        from .viz.recording import EpisodeRecorder

        recorder = EpisodeRecorder(
            args.record,
            tree_name=args.tree,
            jpeg_quality=(
                RECORD_JPEG_QUALITY
                if args.record_jpeg_quality is None
                else args.record_jpeg_quality
            ),
            map_every=RECORD_MAP_EVERY if args.record_map_every is None else args.record_map_every,
        )
    print(
        f"episode {episode.episode_id}: {episode.instruction!r} "
        f"({episode.granularity.value}, {episode.geodesic_distance:.1f} m from the goal)"
    )

    if args.show_tree:  # the tick view: a post-tick handler of the agent's tree

        def show(_tree: object) -> None:
            action = agent.blackboard_value("action")
            name = getattr(action, "name", str(action))
            print(f"--- step {agent.blackboard_value('step')}: {name}")
            print(agent.unicode_tree())

        agent.add_post_tick_handler(show)
    if recorder is not None:
        recorder.attach(agent)

    try:
        result = run_episode(env, agent, episode)
    finally:
        if recorder is not None:
            recorder.close()
    print(f"success: {result.success}")
    print(f"SPL: {result.spl:.3f}   SoftSPL: {result.soft_spl:.3f}")
    print(
        f"steps: {result.steps}   path length: {result.path_length:.2f} m   "
        f"distance to goal: {result.distance_to_goal:.2f} m"
    )
    print(f"outcome: {result.failure_cause}" + (f" ({result.error})" if result.error else ""))
    calls = ", ".join(f"{k} {v}" for k, v in sorted(result.model_calls.items())) or "none"
    print(f"model calls: {sum(result.model_calls.values())} ({calls})")
    if args.topdown:
        from .sim.topdown import save_png
        from .viz.topdown import draw_episode

        print(f"wrote {save_png(args.topdown, draw_episode(env, agent, episode))}")
    if args.record:
        print(f"wrote {args.record}")
    agent.close()
    return 0 if result.error is None else 1


def _robot_profile(args: argparse.Namespace) -> Any:
    """The ``--robot-profile`` file (default: the shipped example) with ``--mode`` applied."""
    from .robot.profile import RobotProfile, load_profile

    profile = load_profile(args.robot_profile)
    mode = getattr(args, "mode", None)
    if mode:
        motion = profile.motion.model_copy(update={"mode": mode})
        profile = RobotProfile.model_validate({**profile.model_dump(), "motion": motion})
    return profile


def _robot_config(args: argparse.Namespace) -> Any:
    """The config for a robot or replay run (``--config`` with the perception flags)."""
    from .core.config import SapNavConfig

    cfg = _with_perception_flags(
        SapNavConfig.from_yaml(args.config) if args.config else SapNavConfig(), args
    )
    if cfg.perception.backend == "sim":
        raise SapNavError(
            "simulated perception reads simulator ground truth, which a robot or a bag does "
            "not have: use --perception hf (perception.hf names the detector, scene_encoder "
            "and image_text models) with --vlm-url for the VLM queries (docs/robot.md)"
        )
    return cfg


def _robot_perception(cfg: Any) -> Any:
    """The configured suite, refused when any part of it is simulated (it would need the
    ground truth a robot does not have: every such part is named)."""
    from .perception.factory import make_perception

    suite = make_perception(cfg)
    parts = (
        "detector",
        "room_classifier",
        "region_matcher",
        "sufficiency_scorer",
        "verifier",
        "scene_encoder",
        "image_text",
    )
    simulated = [
        p
        for p in parts
        if type(getattr(suite, p)).__module__.startswith("sapnav_bt.perception.sim")
    ]
    if simulated:
        raise SapNavError(
            f"perception: {', '.join(simulated)} would be simulated, which needs simulator "
            "ground truth a robot or a bag does not have; name real models in perception.hf "
            "(detector, scene_encoder, image_text; docs/real-models.md) and use --vlm-url for "
            "the rest (docs/robot.md)"
        )
    return suite


def _resolve_tree(args: argparse.Namespace) -> str:
    """``--tree``: a registered name, or a tree file (registered under its path)."""
    from .trees.builders import tree_names

    if args.tree.endswith((".yaml", ".yml")):
        from .trees.files import register_tree_file

        args.tree = register_tree_file(args.tree, name=args.tree, replace=True)
    if args.tree not in tree_names():
        raise SapNavError(
            f"--tree: unknown tree {args.tree!r}; choose from {', '.join(tree_names())}"
        )
    return str(args.tree)


def cmd_robot(args: argparse.Namespace) -> int:
    """Run one episode on a ROS 2 robot through rosbridge; the robot is stopped on any exit."""
    from .core.types import Pose
    from .eval.runner import run_episode
    from .perception.parser import RuleBasedParser
    from .robot.env import RobotEnv, robot_episode
    from .robot.link import make_link
    from .trees.agent import NavAgent

    tree = _resolve_tree(args)
    profile = _robot_profile(args)
    cfg = _robot_config(args)
    suite = _robot_perception(cfg)  # refused before anything connects
    goal = RuleBasedParser().parse(args.instruction)
    episode = robot_episode(args.instruction, goal, Pose(x=0.0, y=0.0), max_steps=args.max_steps)
    link = make_link(
        args.rosbridge,
        profile.bridge.transport,
        connect_timeout=profile.safety.frame_timeout_s,
        reconnect_initial=profile.safety.reconnect_initial_s,
        reconnect_max=profile.safety.reconnect_max_s,
    )
    env = RobotEnv(profile, link)
    recorder = None
    try:
        agent = NavAgent(tree, suite, env.intrinsics, cfg, env.camera_height, env.depth_range)
        env.waypoint_source = lambda: agent.action_path  # waypoint mode: the next waypoint
        if args.record:
            from .viz.recording import EpisodeRecorder

            recorder = EpisodeRecorder(args.record, tree_name=tree)
            recorder.attach(agent)
        print(
            f"robot {profile.name} at {args.rosbridge} ({profile.motion.mode} mode): "
            f"{args.instruction!r}"
        )
        result = run_episode(env, agent, episode)
        agent.close()
    finally:
        env.close()  # zero velocity, goals cancelled: whatever happened above
        if recorder is not None:
            recorder.close()
    print(f"steps: {result.steps}   path length (odometry): {result.path_length:.2f} m")
    print(f"stop called: {result.stop_called}   halted: {env.halted or 'no'}")
    if result.error:
        print(f"outcome: error ({result.error})")
    if args.record:
        print(f"wrote {args.record}")
    return 0 if result.error is None else 1


def cmd_replay(args: argparse.Namespace) -> int:
    """Run the agent open loop over a ROS 2 bag and record what it would have decided."""
    from collections import Counter

    from .core.types import Pose
    from .perception.parser import RuleBasedParser
    from .robot.bag import read_frames, replay
    from .robot.env import robot_episode
    from .trees.agent import NavAgent
    from .viz.recording import EpisodeRecorder

    tree = _resolve_tree(args)
    profile = _robot_profile(args)
    cfg = _robot_config(args)
    suite = _robot_perception(cfg)
    bag = read_frames(args.bag, profile)
    first = bag.frames[0].pose
    goal = RuleBasedParser().parse(args.instruction)
    episode = robot_episode(args.instruction, goal, Pose(x=first.x, y=first.y, yaw=first.yaw))
    agent = NavAgent(
        tree,
        suite,
        bag.intrinsics,
        cfg,
        profile.camera.height_m,
        (profile.camera.min_depth, profile.camera.max_depth),
    )
    with EpisodeRecorder(args.record, tree_name=tree) as recorder:
        recorder.attach(agent)
        steps = replay(bag.frames, bag.intrinsics, agent, episode, stop_at_stop=not args.all)
    agent.close()
    counts = Counter(s.action.name for s in steps)
    print(
        f"{args.bag}: {len(bag.frames)} frames, {len(steps)} decisions "
        f"({', '.join(f'{k} {v}' for k, v in sorted(counts.items()))})"
    )
    stop = next((s for s in steps if s.action.name == "STOP"), None)
    print(f"first STOP: step {stop.step}" if stop is not None else "no STOP")
    print(f"wrote {args.record}")
    return 0


def cmd_sim_serve(args: argparse.Namespace) -> int:
    """Serve one simulator episode as a rosbridge robot until it ends or Ctrl-C."""
    from .core.config import SapNavConfig
    from .core.types import Granularity, HouseRef
    from .eval.metrics import episode_result_from_env
    from .eval.rosbridge_server import LoopbackRosbridge
    from .perception.parser import RuleBasedParser
    from .sim.env import SimEnv
    from .sim.episodes import episode_for_goal, generate_episodes

    cfg = SapNavConfig.from_yaml(args.config) if args.config else SapNavConfig()
    profile = _robot_profile(args)
    house, seed, path = _load_house(args.house, cfg.sim.furnishing)
    ref = HouseRef(seed=seed) if seed is not None else HouseRef(path=str(path))
    if args.instruction:
        parser = RuleBasedParser()
        goal = parser.parse(args.instruction)
        try:
            episode = episode_for_goal(
                house,
                args.instruction,
                goal,
                seed=args.seed,
                house_ref=ref,
                config=cfg,
                parser=parser.parse,
            )
        except ValueError as exc:
            raise SapNavError(str(exc)) from exc
    else:
        level = Granularity(args.granularity)
        found = generate_episodes(
            house,
            1,
            seed=args.seed,
            house_ref=ref,
            config=cfg,
            levels=(level,),
            parser=RuleBasedParser().parse,
        )
        if not found:
            raise SapNavError(f"house {house.name} has no {level.value}-level episode")
        episode = found[0]
    env = SimEnv(cfg, house_loader=lambda _ref: house)
    server = LoopbackRosbridge(
        env,
        episode,
        profile,
        host=args.host,
        port=args.rosbridge,
        heartbeat_hz=args.heartbeat,
        depth_encoding=args.depth_encoding,
    )
    server.start()
    print(
        f"serving {episode.episode_id} at {server.url}: {episode.instruction!r} "
        f"({episode.geodesic_distance:.1f} m); Ctrl-C to end"
    )
    try:
        while not server.finished.wait(0.5):
            pass
    except KeyboardInterrupt:
        print("interrupted")
    finally:
        server.stop()
    r = episode_result_from_env(env, episode)
    print(
        f"steps: {r.steps}   stop called: {r.stop_called}   success: {r.success}   "
        f"distance to goal: {r.distance_to_goal:.2f} m"
    )
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    """Run tree variants over a suite or episode file; print where results went and the SR/SPL
    tables."""
    from .core.config import SapNavConfig
    from .eval.bench import check_variants, run_bench
    from .eval.paper import paper_variants, render_paper_tables, write_paper_tables
    from .eval.report import metric_table
    from .eval.suites import episodes_from_file, get_suite, level_counts, suite_episodes

    if (args.suite is None) == (args.episodes is None):
        raise SapNavError("give exactly one of --suite NAME or --episodes FILE")
    variants = [v.strip() for v in (args.variants or "").split(",") if v.strip()]
    if args.paper_tables:
        variants = list(dict.fromkeys([*variants, *paper_variants()]))
    if not variants:
        raise SapNavError("--variants: give at least one tree variant (or --paper-tables)")
    variants = check_variants(variants)
    base = _with_perception_flags(
        SapNavConfig.from_yaml(args.config) if args.config else SapNavConfig(), args
    )
    out = Path(args.out)
    if args.suite is not None:
        suite = get_suite(args.suite)
        episodes = suite_episodes(suite, out, base)
        cfg, suite_name = suite.config(base), f"{suite.name}@v{suite.version}"
    else:
        episodes = episodes_from_file(args.episodes)
        cfg, suite_name = base, Path(args.episodes).name
    counts = ", ".join(f"{k} {v}" for k, v in level_counts(episodes).items())
    print(
        f"bench: {len(episodes)} episodes ({counts}) x {len(variants)} variants "
        f"[{', '.join(variants)}], profile {args.profile}, "
        f"{args.executor} executor"
        + (f", {args.workers} workers" if args.executor == "local" else "")
    )
    result = run_bench(
        episodes,
        variants,
        args.profile,
        out,
        workers=args.workers,
        executor=args.executor,
        resume=args.resume,
        config=cfg,
        suite=suite_name,
        address=args.address,
        quiet=args.quiet,
    )
    print(
        f"ran {result.ran} task(s), skipped {result.skipped} already done, "
        f"{result.errors} error(s), {result.wall_time_s:.1f} s "
        f"({result.episodes_per_minute:.1f} episodes/min)"
    )
    print("\nSR (%, ± half the 95% CI)\n" + metric_table(result.summary, "SR"))
    print("\nSPL (%, ± half the 95% CI)\n" + metric_table(result.summary, "SPL"))
    written = [result.results_path, result.summary_json, result.summary_md, *result.plots]
    if args.paper_tables:
        print("\n" + render_paper_tables(result.summary))
        written.append(write_paper_tables(result.summary, out))
    print()
    for p in written:
        print(f"wrote {p}")
    if result.ran and result.errors == result.ran:
        print(
            f"sapnav: error: every one of the {result.ran} task(s) run ended in an error "
            f"(see the 'error' field of {result.results_path})",
            file=sys.stderr,
        )
        return 1
    return 0


def cmd_tree_list(args: argparse.Namespace) -> int:
    """Print every registered tree with its description, and the shipped tree files."""
    from .trees.builders import tree_description, tree_names
    from .trees.files import shipped_tree_files

    names = tree_names()
    width = max((len(n) for n in names), default=0)
    for name in names:
        print(f"{name:<{width}}  {tree_description(name)}")
    files = shipped_tree_files()
    if files:
        print(f"\ntree files ({files[0].parent}): {', '.join(p.name for p in files)}")
    return 0


def cmd_tree_show(args: argparse.Namespace) -> int:
    """Draw a registered tree or a tree file at a granularity (unicode, dot, svg, png)."""
    import shutil

    import py_trees

    from .trees.builders import build_tree, tree_names
    from .trees.files import build_from_file, load_tree_file

    target = str(args.tree)
    if target.endswith((".yaml", ".yml")) or Path(target).is_file():
        root = build_from_file(load_tree_file(target), args.granularity, source=target)
    elif target in tree_names():
        root = build_tree(target, args.granularity)
    else:
        raise SapNavError(
            f"unknown tree {target!r}; give a tree file (.yaml) or one of {', '.join(tree_names())}"
        )
    fmt = args.format
    if fmt == "unicode":
        text = py_trees.display.unicode_tree(root)
    else:
        try:
            graph = py_trees.display.dot_tree(root)
            graph.set_name(_dot_id(root.name))  # py_trees names every graph "pastafarianism"
        except ImportError as exc:
            raise SapNavError(f"--format {fmt} needs pydot (pip install pydot): {exc}") from exc
        if fmt == "dot":
            text = graph.to_string()
        else:
            if shutil.which("dot") is None:
                raise SapNavError(
                    f"--format {fmt} needs Graphviz's `dot` program, which is not on PATH: "
                    "install Graphviz (e.g. apt-get install graphviz) or use --format dot"
                )
            if not args.out:
                raise SapNavError(f"--format {fmt} writes a file: give --out FILE.{fmt}")
            out = Path(args.out)
            out.parent.mkdir(parents=True, exist_ok=True)
            data = graph.create(format=fmt)
            out.write_bytes(data if isinstance(data, bytes) else str(data).encode())
            print(f"wrote {out}")
            return 0
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text if text.endswith("\n") else text + "\n", encoding="utf-8")
        print(f"wrote {out}")
    else:
        print(text)
    return 0


def cmd_tree_schema(args: argparse.Namespace) -> int:
    """Print (or write) the JSON Schema of tree files."""
    from .trees.spec import tree_file_schema_text

    text = tree_file_schema_text()
    if args.out:
        Path(args.out).write_text(text, encoding="utf-8")
        print(f"wrote {args.out}")
    else:
        print(text, end="")
    return 0


def _dot_id(name: str) -> str:
    """A DOT graph id from a tree's name (``sapnav[region]`` → ``sapnav_region``)."""
    out = "".join(c if c.isalnum() else "_" for c in name).strip("_")
    return out or "tree"


MAX_INSTRUCTION_CHARS = 2000


def _clip(text: str, n: int = 80) -> str:
    """A short excerpt of user text for messages."""
    return text if len(text) <= n else text[: n - 1] + "…"


def _seed(text: str) -> int:
    """A non-negative integer seed (numpy's generators refuse negative ones)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {_clip(text)!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"a seed is >= 0, got {value}")
    return value


#: ``sapnav run --record`` defaults (the recorder's own): camera JPEG quality, map period.
RECORD_JPEG_QUALITY = 75
RECORD_MAP_EVERY = 5


def _jpeg_quality(text: str) -> int:
    """A JPEG quality, an integer in [1, 100]."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {_clip(text)!r}") from None
    if not 1 <= value <= 100:
        raise argparse.ArgumentTypeError(f"a JPEG quality is in [1, 100], got {value}")
    return value


def _map_every(text: str) -> int:
    """A period in steps, an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {_clip(text)!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"maps are logged at most every step (1), got {value}")
    return value


def _instruction(text: str) -> str:
    """A non-empty instruction of bounded length."""
    if not text.strip():
        raise argparse.ArgumentTypeError("the instruction is empty")
    if len(text) > MAX_INSTRUCTION_CHARS:
        raise argparse.ArgumentTypeError(
            f"{len(text)} characters, more than {MAX_INSTRUCTION_CHARS}: {_clip(text)!r}"
        )
    return text


def _out_dir(text: str) -> str:
    """An output folder: not an existing file."""
    p = Path(text)
    if p.exists() and not p.is_dir():
        raise argparse.ArgumentTypeError(f"{text} exists and is a file, not a folder")
    return text


def _file_with(suffixes: tuple[str, ...]) -> Any:
    def check(text: str) -> str:
        p = Path(text)
        if p.suffix.lower() not in suffixes:
            raise argparse.ArgumentTypeError(f"{text}: the file name must end in {suffixes[0]}")
        if p.is_dir():
            raise argparse.ArgumentTypeError(f"{text} is a folder; give a file name")
        return text

    return check


def _perception_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--perception",
        choices=["sim", "openai", "hf"],
        default=None,
        help="perception backend (default: the config's, else sim); openai sends the VLM "
        "queries and the parser to --vlm-url (the key from the variable named by "
        "perception.openai.api_key_env, OPENAI_API_KEY by default); hf runs the real models "
        "the config's perception.hf names (the hf extra; docs/real-models.md), with the VLM "
        "queries at --vlm-url when given",
    )
    p.add_argument("--vlm-url", default=None, help="OpenAI-compatible endpoint root (…/v1)")
    p.add_argument("--vlm-model", default=None, help="model name as the server knows it")


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (``sapnav run: error: argument --seed: ...``), exit 2;
    ``--help`` still shows the usage."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``sapnav`` command."""
    p = _Parser(
        prog="sapnav",
        description="sapnav-bt: hierarchical open-vocabulary object navigation (SAP-Nav) as "
        "behaviour trees, with an embedded simulator.",
    )
    from ._version import __version__

    p.add_argument("--version", action="version", version=f"sapnav-bt {__version__}")
    p.add_argument("-v", "--verbose", action="count", default=0, help="more logging")
    p.add_argument("--debug", action="store_true", help="show tracebacks of unexpected errors")
    sub = p.add_subparsers(dest="command", required=True)

    sim = sub.add_parser("sim", help="the embedded simulator").add_subparsers(
        dest="sim_command", required=True
    )
    g = sim.add_parser("gen", help="generate a house file and its top-down plan")
    g.add_argument("--seed", type=_seed, required=True)
    g.add_argument("--out", type=_out_dir, required=True, help="output folder")
    g.add_argument("--format", choices=["yaml", "json"], default="yaml")
    g.add_argument(
        "--furnishing",
        choices=["dense", "classic"],
        default="dense",
        help="dense: rooms as full as real homes (default); classic: the earlier, sparser houses",
    )
    g.set_defaults(func=cmd_sim_gen)

    s = sim.add_parser("show", help="plan and first-person views of a house")
    s.add_argument("house", help="house file (.yaml/.json) or a generator seed")
    s.add_argument("--pose", type=_parse_pose, default=None, help="x,y,yaw (metres, radians)")
    s.add_argument("--out", type=_out_dir, default=None, help="output folder")
    s.add_argument("--config", default=None, help="SapNavConfig YAML (camera settings)")
    s.add_argument("--list", action="store_true", help="print the rooms and objects (no pictures)")
    s.set_defaults(func=cmd_sim_show)

    sv = sim.add_parser("serve", help="the simulator as a rosbridge robot (docs/robot.md)")
    sv.add_argument("--rosbridge", type=int, required=True, metavar="PORT", help="port (0: any)")
    sv.add_argument("--host", default="127.0.0.1", help="address to listen on")
    sv.add_argument("--house", default="0", help="generator seed or house file (default 0)")
    sv.add_argument(
        "--granularity", default="scene", choices=["scene", "room", "region", "instance"]
    )
    sv.add_argument("--instruction", type=_instruction, default=None)
    sv.add_argument("--seed", type=_seed, default=0, help="episode seed")
    sv.add_argument("--config", default=None, help="SapNavConfig YAML (camera settings)")
    sv.add_argument("--robot-profile", default=None, help="topic names (default: the example)")
    sv.add_argument("--heartbeat", type=float, default=5.0, help="republish rate (Hz)")
    sv.add_argument("--depth-encoding", choices=["32FC1", "16UC1"], default="32FC1")
    sv.set_defaults(func=cmd_sim_serve, mode=None)

    ep = sub.add_parser("episodes", help="episode files").add_subparsers(
        dest="episodes_command", required=True
    )
    eg = ep.add_parser("gen", help="generate episodes at the four granularities")
    eg.add_argument(
        "--houses", nargs="+", required=True, help="seeds, seed ranges (0-9) or house files"
    )
    eg.add_argument("--per-level", type=int, default=5)
    eg.add_argument("--seed", type=_seed, default=0, help="seed of the episode sampler")
    eg.add_argument("--out", required=True, help="output file (.json or .jsonl)")
    eg.add_argument("--quiet", action="store_true", help="no progress bar")
    eg.set_defaults(func=cmd_episodes_gen)

    ms = sub.add_parser("missions", help="multi-goal missions").add_subparsers(
        dest="missions_command", required=True
    )
    mg = ms.add_parser("gen", help="generate missions of N subtasks per house")
    mg.add_argument(
        "--houses", nargs="+", required=True, help="seeds, seed ranges (0-9) or house files"
    )
    mg.add_argument("--per-mission", type=int, default=5, help="subtasks per mission")
    mg.add_argument("--per-house", type=int, default=2, help="missions per house")
    mg.add_argument("--seed", type=_seed, default=0, help="seed of the mission sampler")
    mg.add_argument("--out", required=True, help="output file (.json or .jsonl)")
    mg.set_defaults(func=cmd_missions_gen)

    r = sub.add_parser("run", help="run one episode in the embedded simulator")
    r.add_argument("--house", default="0", help="generator seed or house file (default 0)")
    r.add_argument(
        "--granularity",
        default="scene",
        choices=["scene", "room", "region", "instance"],
        help="level of the generated instruction (ignored with --instruction)",
    )
    r.add_argument(
        "--instruction", type=_instruction, default=None, help="your own instruction text"
    )
    r.add_argument(
        "--start",
        type=_parse_pose,
        default=None,
        help="start pose x,y,yaw for --instruction (default: drawn)",
    )
    r.add_argument(
        "--tree", default="vlfm", help="tree name (sapnav tree list) or a tree file (.yaml)"
    )
    r.add_argument(
        "--profile",
        default="realistic",
        choices=["perfect", "realistic", "hard"],
        help="simulated perception profile",
    )
    r.add_argument("--config", default=None, help="SapNavConfig YAML")
    r.add_argument("--seed", type=_seed, default=0, help="episode seed")
    r.add_argument(
        "--record", type=_file_with((".rrd",)), default=None, help="write a rerun recording"
    )
    r.add_argument(
        "--record-jpeg-quality",
        type=_jpeg_quality,
        default=None,
        metavar="Q",
        help=f"camera and snapshot JPEG quality in the recording, 1-100 "
        f"(default {RECORD_JPEG_QUALITY}; lower is smaller)",
    )
    r.add_argument(
        "--record-map-every",
        type=_map_every,
        default=None,
        metavar="N",
        help=f"log the map images every N steps (and when the map grows; "
        f"default {RECORD_MAP_EVERY}; higher is smaller)",
    )
    r.add_argument(
        "--topdown", type=_file_with((".png",)), default=None, help="write a top-down PNG"
    )
    r.add_argument("--show-tree", action="store_true", help="print the tree every tick")
    r.add_argument(
        "--mission",
        default=None,
        help="mission file (.json / .jsonl): run each multi-goal mission, print SeqSR@1..5",
    )
    r.add_argument(
        "--episode-id",
        default=None,
        help="replay one episode of --episodes FILE or --suite NAME (as a bench record did)",
    )
    r.add_argument("--episodes", default=None, help="episode file for --episode-id")
    _perception_flags(r)
    r.add_argument(
        "--suite", default=None, help="built-in suite for --episode-id (its camera and budget)"
    )
    r.set_defaults(func=cmd_run)

    b = sub.add_parser("bench", help="run tree variants side by side over a suite")
    src = b.add_mutually_exclusive_group(required=True)
    src.add_argument("--suite", default=None, help="built-in suite: smoke, dev or full")
    src.add_argument("--episodes", default=None, help="episode file (.json / .jsonl)")
    b.add_argument("--variants", default="", help="comma-separated tree names (sapnav tree list)")
    b.add_argument(
        "--profile",
        default="realistic",
        choices=["perfect", "realistic", "hard"],
        help="simulated perception profile",
    )
    b.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    b.add_argument("--executor", choices=["local", "ray"], default="local")
    b.add_argument("--address", default=None, help="Ray address (e.g. auto, ray://host:10001)")
    b.add_argument("--config", default=None, help="SapNavConfig YAML")
    b.add_argument("--out", type=_out_dir, required=True, help="output folder")
    b.add_argument("--resume", action="store_true", help="skip episodes already in results")
    b.add_argument(
        "--paper-tables", action="store_true", help="also run and print the paper's tables"
    )
    b.add_argument("--quiet", action="store_true", help="no progress bar")
    _perception_flags(b)
    b.set_defaults(func=cmd_bench)
    rb = sub.add_parser("robot", help="one episode on a ROS 2 robot through rosbridge")
    rb.add_argument("--rosbridge", required=True, help="ws://HOST:9090 (rosbridge_server)")
    rb.add_argument("--instruction", type=_instruction, required=True)
    rb.add_argument("--robot-profile", default=None, help="robot profile YAML (docs/robot.md)")
    rb.add_argument(
        "--mode",
        choices=["discrete", "waypoint"],
        default=None,
        help="override the profile's motion.mode",
    )
    rb.add_argument("--tree", default="vlfm", help="tree name or tree file (.yaml)")
    rb.add_argument("--config", default=None, help="SapNavConfig YAML")
    rb.add_argument("--max-steps", type=int, default=500, help="action budget")
    rb.add_argument(
        "--record", type=_file_with((".rrd",)), default=None, help="write a rerun recording"
    )
    _perception_flags(rb)
    rb.set_defaults(func=cmd_robot)

    rp = sub.add_parser("replay", help="the agent open loop over a ROS 2 bag")
    rp.add_argument("bag", help="rosbag2 folder (sqlite3 or MCAP) or .mcap file")
    rp.add_argument("--instruction", type=_instruction, required=True)
    rp.add_argument("--robot-profile", default=None, help="robot profile YAML (docs/robot.md)")
    rp.add_argument("--tree", default="vlfm", help="tree name or tree file (.yaml)")
    rp.add_argument("--config", default=None, help="SapNavConfig YAML")
    rp.add_argument(
        "--record",
        type=_file_with((".rrd",)),
        default="replay.rrd",
        help="the rerun recording to write (default replay.rrd)",
    )
    rp.add_argument("--all", action="store_true", help="go on after the agent's first STOP")
    _perception_flags(rp)
    rp.set_defaults(func=cmd_replay, mode=None)
    t = sub.add_parser("tree", help="behaviour trees: list, show, file schema").add_subparsers(
        dest="tree_command", required=True
    )
    tl = t.add_parser("list", help="registered trees and their descriptions")
    tl.set_defaults(func=cmd_tree_list)
    ts = t.add_parser("show", help="draw a tree (a registered name or a tree file)")
    ts.add_argument("tree", help="tree name (sapnav tree list) or tree file (.yaml)")
    ts.add_argument(
        "--granularity", default="region", choices=["scene", "room", "region", "instance"]
    )
    ts.add_argument("--format", default="unicode", choices=["unicode", "dot", "svg", "png"])
    ts.add_argument("--out", default=None, help="write to FILE (required for svg/png)")
    ts.set_defaults(func=cmd_tree_show)
    tsc = t.add_parser("schema", help="the JSON Schema of tree files (for editors)")
    tsc.add_argument("--out", default=None, help="write to FILE instead of printing")
    tsc.set_defaults(func=cmd_tree_schema)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``sapnav`` console script."""
    args = build_parser().parse_args(argv)
    level = logging.WARNING - 10 * min(args.verbose, 2)
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    import signal
    import threading

    def _terminate(signum: int, frame: object) -> None:
        raise KeyboardInterrupt  # unwinds like Ctrl-C: files closed, workers ended

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _terminate)
    try:
        return int(args.func(args))
    except SapNavError as exc:
        print(f"sapnav: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped to a reader that closed it (`| head`): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except OSError as exc:  # a folder that cannot be written, a disk that is full
        where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
        print(f"sapnav: error: {exc.strerror or exc}{where}", file=sys.stderr)
        if args.debug:
            raise
        return 2
    except KeyboardInterrupt:
        hint = ""
        if getattr(args, "command", None) == "bench":
            hint = (
                f"; the records written so far are kept in {args.out}: rerun the same "
                "command with --resume to finish"
            )
        print(f"sapnav: interrupted{hint}", file=sys.stderr)
        return 130
    except Exception as exc:  # a defect: one line, the traceback on request
        if args.debug:
            raise
        print(
            f"sapnav: unexpected error: {type(exc).__name__}: {_clip(str(exc), 300)} "
            "(run with --debug for the traceback)",
            file=sys.stderr,
        )
        return 1


if __name__ == "__main__":
    sys.exit(main())
