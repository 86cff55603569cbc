"""Stage 1, the data: the arm's kinematics and the trajectory datasets it generates."""
