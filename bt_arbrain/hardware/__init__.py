"""Real hardware behind the `Robot` and `Camera` protocols: a Franka FR3 through libfranka
(`franka`, extra `[franka]`), an Intel RealSense camera and its recordings (`realsense`,
extra `[realsense]`), and eye-to-hand calibration (`hand_eye`).

Nothing here is imported by the brain or by a simulated run; the optional libraries are
imported only when a hardware object is made.
"""
