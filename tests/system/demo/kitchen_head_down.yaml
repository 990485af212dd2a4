# The paper's planning scene (Vahrenkamp et al., Fig. 3b): ARMAR-III at the origin in front of a
# sideboard (top at z = 0.95 m, front edge 0.45 m ahead of the platform centre), the mashed-potatoes
# box (6 x 11 x 18 cm) standing on it between the hands, and three obstacles close behind and beside
# it (cereal box, jar, cup) so that free space is limited. Both hands can grasp the box.
# Grasps are TCP poses in the object frame (centre of the box, axes of the world): TCP z is the
# approach direction and points into the object; the TCP sits on the approach line through the box
# centre, 1 cm outside the box. Every approach comes from the robot's side, from the front-left for
# the left hand, 30 to 60 deg from straight ahead (ARMAR-III's wrist bends only about 30 deg, so
# straight-ahead approaches at the body's midline and straight-down grasps 0.44 m in front of the
# shoulders are out of reach): 7 side grasps (horizontal approach; three heights; TCP x down, or
# rolled 45 / 90 deg about the approach), one 20 deg and two 40 deg from above (top grasps). The
# right hand's grasps mirror the left hand's in the object's xz plane.
robot: ../../../robots/armar3/armar3.urdf
end_effectors: ../../../robots/armar3/armar3.eef.yaml
robot_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
# The head looks down at the sideboard (neck pitch and head tilt -0.4 rad), so the eye cameras
# see the target and the obstacles (perception); the arms hang at their zero positions.
start: {head_tilt: -0.6}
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
