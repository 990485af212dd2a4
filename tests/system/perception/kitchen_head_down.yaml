# The kitchen scene (scenes/kitchen.yaml: same obstacles, target and grasps) with the head looking
# down at the sideboard (neck pitch -0.4, head tilt -0.4: every body of the scene is in view of
# both eye cameras, and the head is clear of the torso; from about -0.5/-0.5 on the head_tilt_link
# collides with hip_yaw_link/head_base in the planner's model) and the left arm turned in so the
# left hand marker is in view too, collision-free. Used by the perception tests and
# scenes/perception.yaml, which need the cameras to see something.
robot: ../../../robots/armar3/armar3.urdf
end_effectors: ../../../robots/armar3/armar3.eef.yaml
robot_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
start: {neck_1_pitch: -0.4, head_tilt: -0.4, shoulder_1_left: -0.3, upperarm_left: -0.7, elbow_left: 0.3}
obstacles:
  - {name: sideboard, box: [0.55, 1.6, 0.95], pose: {xyz: [0.725, 0, 0.475], rpy: [0, 0, 0]}}
  - {name: cereal_box, box: [0.07, 0.19, 0.28], pose: {xyz: [0.68, 0, 1.09], rpy: [0, 0, 0]}}
  - {name: jar, cylinder: [0.045, 0.16], pose: {xyz: [0.63, 0.19, 1.03], rpy: [0, 0, 0]}}
  - {name: cup, cylinder: [0.04, 0.10], pose: {xyz: [0.62, -0.18, 1], rpy: [0, 0, 0]}}
objects:
  - name: mashed_potatoes
    box: [0.06, 0.11, 0.18]
    pose: {xyz: [0.56, 0, 1.04], rpy: [0, 0, 0]}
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
