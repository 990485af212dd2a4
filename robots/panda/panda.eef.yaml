# End effector and self-collision rules of the Franka Panda (MotionBenchMaker's spherized model).
# Written from robots/panda/panda.srdf: its chain panda_link0 -> panda_link8, its end effector
# 'hand' (panda_hand and the two fingers), and every <disable_collisions> pair of the SRDF.
# Format: see robots/armar3/armar3.eef.yaml (read by framework/robotics/model/end_effector_set.hpp).

robot: panda
end_effectors:
  hand:
    chain: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
    tcp: panda_grasptarget
    hand_links: [panda_link8, panda_hand, panda_leftfinger, panda_rightfinger, panda_grasptarget]
disabled_collisions:
  - {link1: panda_link0, link2: panda_link1, reason: adjacent}
  - {link1: panda_link0, link2: panda_link2, reason: never}
  - {link1: panda_link0, link2: panda_link3, reason: never}
  - {link1: panda_link0, link2: panda_link4, reason: never}
  - {link1: panda_link1, link2: panda_link2, reason: adjacent}
  - {link1: panda_link1, link2: panda_link3, reason: never}
  - {link1: panda_link1, link2: panda_link4, reason: never}
  - {link1: panda_link2, link2: panda_link3, reason: adjacent}
  - {link1: panda_link2, link2: panda_link4, reason: never}
  - {link1: panda_link2, link2: panda_link6, reason: never}
  - {link1: panda_link3, link2: panda_link4, reason: adjacent}
  - {link1: panda_link3, link2: panda_link5, reason: never}
  - {link1: panda_link3, link2: panda_link6, reason: never}
  - {link1: panda_link3, link2: panda_link7, reason: never}
  - {link1: panda_link4, link2: panda_link5, reason: adjacent}
  - {link1: panda_link4, link2: panda_link6, reason: never}
  - {link1: panda_link4, link2: panda_link7, reason: never}
  - {link1: panda_link5, link2: panda_link6, reason: adjacent}
  - {link1: panda_link6, link2: panda_link7, reason: adjacent}
  - {link1: panda_hand, link2: panda_leftfinger, reason: adjacent}
  - {link1: panda_hand, link2: panda_rightfinger, reason: adjacent}
  - {link1: panda_leftfinger, link2: panda_rightfinger, reason: default}
  - {link1: panda_hand, link2: panda_link3, reason: never}
  - {link1: panda_hand, link2: panda_link4, reason: never}
  - {link1: panda_hand, link2: panda_link6, reason: never}
  - {link1: panda_hand, link2: panda_link7, reason: adjacent}
  - {link1: panda_leftfinger, link2: panda_link3, reason: never}
  - {link1: panda_leftfinger, link2: panda_link4, reason: never}
  - {link1: panda_leftfinger, link2: panda_link6, reason: never}
  - {link1: panda_leftfinger, link2: panda_link7, reason: never}
  - {link1: panda_link3, link2: panda_rightfinger, reason: never}
  - {link1: panda_link4, link2: panda_rightfinger, reason: never}
  - {link1: panda_link6, link2: panda_rightfinger, reason: never}
  - {link1: panda_link7, link2: panda_rightfinger, reason: never}
