# Where the robot is: the corridor's walls and the robot's geometry
# (world.hpp), distances to walls, what a range sensor's cone sees and the
# bicycle model's motion (geometry.cpp). The corridor loop moves the robot
# with it; the displacement rules judge the track with it.
servoscope_stage(world SOURCES geometry.cpp LINKS servoscope_base)
