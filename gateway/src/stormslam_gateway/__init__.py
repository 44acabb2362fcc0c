"""stormslam gateway: the robot side of stormslam.

Reads ROS1/ROS2 bags, CARMEN logs and Simbad CSV files into laser readings, streams them to the
SLAM cloud in the stormslam wire format (docs/wire-format.md) over AMQP, and writes the poses and
maps that come back.
"""
