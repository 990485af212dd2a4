# kitchen.yaml one metre further away (paper, section III: "if the robot should grasp an object
# which is far away, the joints responsible for moving the robot around have to be included"): the
# sideboard's front edge 1.45 m ahead of the platform centre and the mashed-potatoes box 1.56 m
# ahead, beyond the reach of an arm and of the hip. The robot must drive: with the platform the
# planner reaches the grasps of kitchen.yaml (same objects, same grasps, all 1 m further); without
# it, every grasp is beyond reach (no_ik_solution).
robot: ../robots/armar3/armar3.urdf
end_effectors: ../robots/armar3/armar3.eef.yaml
robot_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
# The base may drive (the platform: block of the end-effector file); --no-platform keeps it still.
platform: free
# The head looks down at the sideboard (neck pitch and head tilt -0.4 rad), so the eye cameras
# see the target and the obstacles (perception); the arms hang at their zero positions.
start: {neck_1_pitch: -0.4, head_tilt: -0.4}
obstacles:
  - {name: sideboard, box: [0.55, 1.6, 0.95], pose: {xyz: [1.725, 0, 0.475], rpy: [0, 0, 0]}}
  - {name: cereal_box, box: [0.07, 0.19, 0.28], pose: {xyz: [1.68, 0, 1.09], rpy: [0, 0, 0]}}
  - {name: jar, cylinder: [0.045, 0.16], pose: {xyz: [1.63, 0.19, 1.03], rpy: [0, 0, 0]}}
  - {name: cup, cylinder: [0.04, 0.10], pose: {xyz: [1.62, -0.18, 1], rpy: [0, 0, 0]}}
objects:
  - name: mashed_potatoes
    box: [0.06, 0.11, 0.18]
    pose: {xyz: [1.56, 0, 1.04], rpy: [0, 0, 0]}
    grasps:
      left:
        - {name: l_side_30, pose: {xyz: [-0.0549759526, 0.0317403811, 0], rpy: [0, 1.57079633, -0.523598776]}}
        - {name: l_side_45, pose: {xyz: [-0.0495710678, 0.0495710678, 0], rpy: [0, 1.57079633, -0.785398163]}}
        - {name: l_side_60, pose: {xyz: [-0.0363156986, 0.0629006351, 0], rpy: [0, 1.57079633, -1.04719755]}}
        - {name: l_side_45_roll45, pose: {xyz: [-0.0495710678, 0.0495710678, 0], rpy: [1.57079633, 0.785398163, 0.785398163]}}
        - {name: l_side_45_roll90, pose: {xyz: [-0.0495710678, 0.0495710678, 0], rpy: [1.57079633, 0, 0.785398163]}}
        - {name: l_side_30_high, pose: {xyz: [-0.0549759526, 0.0317403811, 0.045], rpy: [0, 1.57079633, -0.523598776]}}
        - {name: l_side_60_low, pose: {xyz: [-0.0363156986, 0.0629006351, -0.04], rpy: [0, 1.57079633, -1.04719755]}}
        - {name: l_side_45_down20, pose: {xyz: [-0.0646264512, 0.0646264512, 0.0332652793], rpy: [3.14159265, 1.22173048, 2.35619449]}}
        - {name: l_top_45, pose: {xyz: [-0.0616931668, 0.0616931668, 0.0732091883], rpy: [3.14159265, 0.872664626, 2.35619449]}}
        - {name: l_top_60, pose: {xyz: [-0.044365203, 0.0768427856, 0.0744536509], rpy: [3.14159265, 0.872664626, 2.0943951]}}
      right:
        - {name: r_side_30, pose: {xyz: [-0.0549759526, -0.0317403811, 0], rpy: [0, 1.57079633, 0.523598776]}}
        - {name: r_side_45, pose: {xyz: [-0.0495710678, -0.0495710678, 0], rpy: [0, 1.57079633, 0.785398163]}}
        - {name: r_side_60, pose: {xyz: [-0.0363156986, -0.0629006351, 0], rpy: [0, 1.57079633, 1.04719755]}}
        - {name: r_side_45_roll45, pose: {xyz: [-0.0495710678, -0.0495710678, 0], rpy: [-1.57079633, 0.785398163, -0.785398163]}}
        - {name: r_side_45_roll90, pose: {xyz: [-0.0495710678, -0.0495710678, 0], rpy: [-1.57079633, 0, -0.785398163]}}
        - {name: r_side_30_high, pose: {xyz: [-0.0549759526, -0.0317403811, 0.045], rpy: [0, 1.57079633, 0.523598776]}}
        - {name: r_side_60_low, pose: {xyz: [-0.0363156986, -0.0629006351, -0.04], rpy: [0, 1.57079633, 1.04719755]}}
        - {name: r_side_45_down20, pose: {xyz: [-0.0646264512, -0.0646264512, 0.0332652793], rpy: [3.14159265, 1.22173048, -2.35619449]}}
        - {name: r_top_45, pose: {xyz: [-0.0616931668, -0.0616931668, 0.0732091883], rpy: [3.14159265, 0.872664626, -2.35619449]}}
        - {name: r_top_60, pose: {xyz: [-0.044365203, -0.0768427856, 0.0744536509], rpy: [3.14159265, 0.872664626, -2.0943951]}}
target: mashed_potatoes
