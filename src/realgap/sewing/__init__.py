"""The sewing pipeline (thesis ch. 3): a stitch better than every demonstration it was learned from.

demos (novice generator, files) -> trajectory (smoothing, mandrel frame, DTW) -> space (voxels, A*)
-> kinematics (IK, collisions) -> lattice (the agent's actions) -> env + learn (DQN, Eq. 3.1)
-> evaluate, figures; pipeline and report hold the stage functions.
"""
