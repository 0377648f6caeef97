"""A controller whose output depends on its history (an integral and a
counter), for the save/restore, clone and reset tests: a restore that lost
the object's attributes would change the trajectory."""


class SurgePI:
    dofs = "u"
    rate = 10.0

    def __init__(self, target=0.4, kp=150.0, ki=60.0):
        self.target, self.kp, self.ki = float(target), float(kp), float(ki)
        self.integral = 0.0
        self.calls = 0

    def compute(self, state, ref, t, dt):
        self.calls += 1
        e = self.target - state[6]
        self.integral += e * dt
        return [self.kp * e + self.ki * self.integral + 0.1 * (self.calls % 7), 0, 0, 0, 0, 0]
