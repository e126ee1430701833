"""efn-pilot: EdgeFlowNet optical flow to MAVLink setpoints for a small quadrotor."""

__version__ = "0.1.0"
