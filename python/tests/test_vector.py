"""fathom.VectorEnv: the vector API contract, zero-copy buffers, autoreset,
and env i == a single World with that env's seed and randomized values, bit
for bit (run by ctest: python_module)."""
import os
import unittest

import numpy as np

import fathom

ROOT = os.environ.get("FATHOM_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
THRUST = os.path.join(ROOT, "worlds", "python", "rov_thrusters.world")


def data_ptr(a):
    return a.__array_interface__["data"][0]


class RawEnv(unittest.TestCase):
    def test_contract_and_zero_copy(self):
        env = fathom.VectorEnv(THRUST, num_envs=4, action="thrust", control_rate=10, max_episode_steps=3)
        self.assertEqual(env.single_action_space.shape, (8,))
        self.assertEqual(env.observation_space.shape, (4, 12))
        obs, info = env.reset(seed=7)
        self.assertEqual(obs.shape, (4, 12))
        self.assertEqual(obs.dtype, np.float64)
        self.assertFalse(obs.flags.writeable)
        self.assertEqual(list(info["seed"]), [7, 8, 9, 10])
        ptr = data_ptr(obs)
        actions = np.zeros((4, 8))
        actions[:, :4] = [10, 10, -10, -10]
        for k in range(2):
            obs2, reward, terminated, truncated, info = env.step(actions)
            self.assertEqual(data_ptr(obs2), ptr)  # the same C++ buffer every step: no per-step allocation
            self.assertEqual(reward.shape, (4,))
            self.assertEqual(terminated.dtype, bool)
            self.assertFalse(truncated.any())
        self.assertAlmostEqual(env.times[0], 0.2)
        obs3, _, _, truncated, info = env.step(actions)
        self.assertTrue(truncated.all())  # max_episode_steps = 3: autoreset
        self.assertEqual(len(info["final_observation"]), 4)
        self.assertGreater(info["final_observation"][0][6], 0)
        self.assertEqual(env.times[0], 0.0)
        with self.assertRaises(fathom.InputError):
            env.step(np.zeros((4, 3)))

    def test_no_per_step_allocation(self):
        import tracemalloc
        n = 256
        env = fathom.VectorEnv(THRUST, num_envs=n, action="thrust", max_episode_steps=10**6)
        env.reset(seed=0)
        a = np.full((n, 8), 3.0)
        first = env.step(a)
        tracemalloc.start()
        try:
            for _ in range(20):
                out = env.step(a)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        # numpy reports its buffers to tracemalloc: one (n, 12) copy would be 24 kB
        self.assertLess(peak, n * 12 * 8 // 4)
        for x, y in zip(first[:4], out[:4]):
            self.assertIs(x, y)  # obs, reward, terminated, truncated: the same arrays every step

    def test_env_i_is_a_world_with_its_seed(self):
        env = fathom.VectorEnv(THRUST, num_envs=3, action="thrust", control_rate=10)
        obs, info = env.reset(seed=11)
        rng = np.random.default_rng(0)
        acts = [rng.uniform(-20, 20, (3, 8)) for _ in range(5)]
        for a in acts:
            env.step(a)
        for i in range(3):
            w = fathom.World(THRUST, seed=int(info["seed"][i]))
            for a in acts:
                w.set_thrust("rov", a[i])
                w.step(round(env.control_dt / w.dt))
            self.assertEqual(env.save_state(i), w.save_state())
            self.assertEqual(env.raw_state[i].tobytes(), w.state().tobytes())

    def test_threads_do_not_change_results(self):
        out = []
        for threads in (1, 2):
            env = fathom.VectorEnv(THRUST, num_envs=5, action="thrust", threads=threads)
            env.reset(seed=3)
            a = np.tile(np.linspace(-15, 15, 8), (5, 1))
            for _ in range(3):
                obs, *_ = env.step(a)
            out.append(np.array(obs))
        self.assertEqual(out[0].tobytes(), out[1].tobytes())


class Tasks(unittest.TestCase):
    def test_randomized_env_is_a_world_with_those_values(self):
        env = fathom.VectorEnv(num_envs=3, seed=1, task="station_keeping")
        obs, info = env.reset(seed=1)
        self.assertEqual(obs.shape, (3, 13))
        r = info["randomized"]
        self.assertEqual(set(r[0]), {"plugin[water_current].speed", "plugin[water_current].direction"})
        self.assertNotEqual(r[0]["plugin[water_current].speed"], r[1]["plugin[water_current].speed"])
        rng = np.random.default_rng(5)
        acts = [rng.uniform(-1, 1, (3, 4)) for _ in range(4)]
        raw = []
        for a in acts:
            env.step(a)
            raw.append(np.array(env._raw_actions))
        task = env.task
        for i in range(3):
            w = fathom.World(env.world, seed=int(info["seed"][i]),
                             overrides=env.overrides + fathom.overrides_list(r[i]))
            for k in range(len(acts)):
                w.set_wrench("rov", raw[k][i], dofs=task.dofs)
                w.step(100)
            self.assertEqual(env.save_state(i), w.save_state())
            self.assertEqual(env.raw_state[i].tobytes(), w.measured_state().tobytes())

    def test_mass_randomization(self):
        # The vehicle's mass (a URDF value) through <vehicle mass_scale>: each env
        # gets its own; the restoring plugin's buoyancy is the model's, so a
        # heavier vehicle sinks (w > 0, NED) and a lighter one rises, in the
        # order of the sampled masses; env i is the World with that env's values.
        env = fathom.VectorEnv(THRUST, num_envs=3, seed=7, action="thrust", control_rate=10,
                               randomize={"vehicle[rov].mass_scale": ("uniform", 0.7, 1.4)})
        obs, info = env.reset(seed=7)
        scales = [float(info["randomized"][i]["vehicle[rov].mass_scale"]) for i in range(3)]
        self.assertEqual(len(set(scales)), 3)
        self.assertTrue(all(0.7 <= x <= 1.4 for x in scales))
        a = np.zeros((3, 8))
        for _ in range(5):
            env.step(a)
        heave = np.array(env.raw_state[:, 8])
        order = np.argsort(scales)
        self.assertTrue(np.all(np.diff(heave[order]) > 0), (scales, heave))
        for i in range(3):
            self.assertEqual(heave[i] > 0, scales[i] > 1.0)
            w = fathom.World(THRUST, seed=int(info["seed"][i]),
                             overrides=fathom.overrides_list(info["randomized"][i]))
            for _ in range(5):
                w.set_thrust("rov", a[i])
                w.step(round(env.control_dt / w.dt))
            self.assertEqual(env.save_state(i), w.save_state())

    def test_every_task_steps(self):
        for name in fathom.tasks.TASKS:
            env = fathom.VectorEnv(num_envs=2, seed=0, task=name)
            obs, info = env.reset()
            self.assertEqual(obs.shape, (2,) + env.single_observation_space.shape, name)
            a = np.zeros((2,) + env.single_action_space.shape)
            obs, reward, term, trunc, info = env.step(a)
            self.assertTrue(np.isfinite(obs).all(), name)
            self.assertTrue(np.isfinite(reward).all(), name)

    def test_unknown_task(self):
        with self.assertRaises(fathom.InputError):
            fathom.VectorEnv(num_envs=1, task="no_such_task")


if __name__ == "__main__":
    unittest.main()
