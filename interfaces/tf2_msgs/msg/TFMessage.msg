# A batch of transforms, each from header.frame_id to child_frame_id at header.stamp (/tf).
geometry_msgs/TransformStamped[] transforms
