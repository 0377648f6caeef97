"""A Python controller: heading and surge for fathom, usable both ways:

    fathom.World("worlds/python/heading_python.world")               # the world file loads it
    fathom.World("worlds/default.world", controllers=[Heading()])     # or from Python

compute() gets the measured state and the references (12 values each: x y z
roll pitch yaw u v w p q r, NED/FRD, SI, rad), the time and the controller
period, and returns the body wrench X Y Z K M N; only its DOFs (dofs) count.
"""
import math


class Heading:
    dofs = "u yaw"
    rate = 10.0

    def __init__(self, kp_yaw=40.0, kd_yaw=20.0, kp_u=200.0, yaw=1.0, u=0.3):
        self.kp_yaw, self.kd_yaw, self.kp_u = kp_yaw, kd_yaw, kp_u
        self.yaw, self.u = yaw, u
        self.updates = 0

    def compute(self, state, ref, t, dt):
        self.updates += 1
        e = (self.yaw - state[5] + math.pi) % (2 * math.pi) - math.pi
        return [self.kp_u * (self.u - state[6]), 0.0, 0.0, 0.0, 0.0, self.kp_yaw * e - self.kd_yaw * state[11]]

    def reset(self):
        self.updates = 0


class Faulty(Heading):
    def compute(self, state, ref, t, dt):
        if t >= 1.0:
            raise RuntimeError("sensor fault at t=%.1f" % t)
        return super().compute(state, ref, t, dt)
