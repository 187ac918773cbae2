# sapnav-bt robot profile: a typical wheeled base with an Intel RealSense-style RGB-D camera,
# wheel odometry on /odom and Nav2 (docs/robot.md). Every key is optional; a misspelt key is
# an error naming it. Units: metres, seconds, radians per second, degrees where named _deg.
name: rgbd-base
topics:
  color: /camera/color/image_raw          # sensor_msgs/Image (rgb8, bgr8, rgba8, bgra8, mono8)
  color_compressed: false                 # true: sensor_msgs/CompressedImage (jpeg/png)
  depth: /camera/aligned_depth_to_color/image_raw   # 16UC1 (mm) or 32FC1 (m), aligned to colour
  depth_compressed: false                 # true: CompressedImage, 16-bit png (compressedDepth)
  camera_info: /camera/color/camera_info  # sensor_msgs/CameraInfo of the colour camera
  odometry: /odom                         # nav_msgs/Odometry; null: TF edge frames.odom -> frames.base
  tf: /tf                                 # tf2_msgs/TFMessage (used when odometry is null)
  cmd_vel: /cmd_vel                       # geometry_msgs/Twist (discrete mode)
  navigate_action: /navigate_to_pose      # nav2_msgs/action/NavigateToPose (waypoint mode)
  estop: /sapnav/estop                    # std_msgs/Bool: true halts the tree; null: none
  status: /sapnav/status                  # std_msgs/String the bridge publishes ("stop")
frames:
  odom: odom                              # the frame the agent maps in
  base: base_link
  goal: null                              # Nav2 goal frame (default: frames.odom)
camera:
  height_m: 0.88                          # optical centre above the floor
  min_depth: 0.3                          # nearer readings become 0 ("no reading")
  max_depth: 5.0                          # farther readings become 0
motion:
  mode: discrete                          # discrete (cmd_vel) or waypoint (Nav2 goals)
  discrete_control: odometry              # odometry-closed moves, or timed (speed x time)
  forward_step_m: 0.25
  turn_angle_deg: 30.0
  linear_speed: 0.25                      # m/s of a forward move
  angular_speed: 0.6                      # rad/s of a turn
  max_linear_speed: 0.5                   # hard limits: a command above them is clamped
  max_angular_speed: 1.2
  control_rate_hz: 20.0
  move_timeout_factor: 3.0                # odometry mode: give up after 3x the nominal time
  position_tolerance_m: 0.02              # odometry mode: a move is done this close ...
  yaw_tolerance_deg: 3.0                  # ... and a turn this close
  settle_s: 0.1                           # wait after a move before taking the next frame
  goal_timeout_s: 30.0                    # waypoint mode: cancel a goal after this long
  waypoint_target: path                   # waypoint mode: path (the planner's next waypoint) or action
  waypoint_lookahead_m: 0.75              # waypoint mode: how far along the path a goal lies
safety:
  stale_after_s: 0.5                      # sensor data older than this stops the robot
  frame_timeout_s: 10.0                   # no fresh frame for this long ends the episode
  reconnect_initial_s: 0.5                # reconnect backoff: first delay ...
  reconnect_max_s: 10.0                   # ... growing to at most this
  sync_slop_s: 0.05                       # colour/depth stamps may differ by this much
  odom_slop_s: 0.1                        # odometry stamp within this of the image's
  max_pose_jump_m: 1.0
bridge:
  transport: roslibpy                     # roslibpy (JSON) or cbor (binary images, faster)
