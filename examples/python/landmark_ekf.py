"""A wmsim world model in Python, numpy only: variant PyEKF.

Run it beside the built-ins:
    wmsim sweep --plugin examples/python/landmark_ekf.py --variants O,T,PyEKF --out out/py

- Own pose: an extended Kalman filter over (x, y, theta), predicted with odometry, corrected with
  the compass and with each landmark sighting, matched to the map landmark nearest to where the
  prediction puts it (landmarks are unlabeled).
- Ball: a constant-velocity Kalman filter over (x, y, vx, vy), fed by the own sightings and by
  the teammates' broadcast ones; sightings older than the estimate are skipped.
- Teammates: as they broadcast themselves.
Every estimate is reported with its covariance.
"""
import numpy as np


def rot(theta):
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def wrap(a):
    return (a + np.pi) % (2.0 * np.pi) - np.pi


class PyEKF:
    """EKF localization with landmarks and compass, ball Kalman filter (numpy)"""

    def __init__(self, setup):
        self.me = setup["self"]
        self.map = np.asarray(setup["landmarks"], dtype=float).reshape(-1, 2)
        self.sm = setup["sensor_model"]
        self.x = np.array(setup["start_pose"], dtype=float)
        self.P = np.diag([0.05 ** 2, 0.05 ** 2, 0.05 ** 2])
        self.t = 0.0
        self.twist = np.zeros(3)
        self.ball = None  # (state, covariance, time)
        self.mates = {}

    def vision_cov(self, d):
        va = self.sm["vision_variance_along"] * d + self.sm["vision_variance_floor"]
        vc = self.sm["vision_variance_across"] * d + self.sm["vision_variance_floor"]
        return np.diag([va, vc])

    def on_sensor_frame(self, f):
        dt = f["t"] - self.t if self.t > 0 else 0.03
        self.t = f["t"]
        d = np.asarray(f["odometry"], dtype=float)
        # Prediction: compose the odometry displacement (robot frame) onto the pose.
        th = self.x[2]
        self.x[:2] += rot(th) @ d[:2]
        self.x[2] = wrap(th + d[2])
        G = np.eye(3)
        G[:2, 2] = rot(th) @ np.array([-d[1], d[0]])
        k = self.sm["odometry_variance_per_metre"] * np.hypot(d[0], d[1]) + self.sm["odometry_variance_floor"]
        kr = self.sm["odometry_variance_per_radian"] * abs(d[2]) + self.sm["odometry_variance_floor"]
        self.P = G @ self.P @ G.T + np.diag([k, k, kr])
        self.twist = d / dt if dt > 0 else np.zeros(3)
        # The compass.
        H = np.array([[0.0, 0.0, 1.0]])
        self.update(np.array([wrap(f["compass"] - self.x[2])]), H, np.array([[self.sm["compass_sigma"] ** 2]]))
        # Each landmark sighting, matched to the nearest map landmark.
        for z in np.asarray(f["landmarks"], dtype=float).reshape(-1, 2):
            R_th = rot(self.x[2])
            seen_at = self.x[:2] + R_th @ z
            j = int(np.argmin(np.sum((self.map - seen_at) ** 2, axis=1)))
            delta = self.map[j] - self.x[:2]
            expected = R_th.T @ delta
            dist = np.hypot(z[0], z[1])
            if np.hypot(*(expected - z)) > 0.5 + 0.2 * dist:
                continue  # too far from any landmark: no match
            Hx = np.zeros((2, 3))
            Hx[:, :2] = -R_th.T
            Hx[:, 2] = R_th.T @ np.array([delta[1], -delta[0]])
            axis = rot(np.arctan2(z[1], z[0]))
            R = axis @ self.vision_cov(dist) @ axis.T
            self.update(z - expected, Hx, R)
        pose = self.x.copy()
        if f["ball"] is not None:
            self.ball_sighting(f["t"], pose, np.asarray(f["ball"], dtype=float))
        return {"pose": pose, "twist": self.twist}

    def update(self, innovation, H, R):
        S = H @ self.P @ H.T + R
        K = self.P @ H.T @ np.linalg.inv(S)
        self.x = self.x + K @ innovation
        self.x[2] = wrap(self.x[2])
        self.P = (np.eye(3) - K @ H) @ self.P
        self.P = 0.5 * (self.P + self.P.T)

    def ball_sighting(self, t, observer, b):
        z = observer[:2] + rot(observer[2]) @ b
        axis = rot(observer[2] + np.arctan2(b[1], b[0]))
        R = axis @ self.vision_cov(np.hypot(b[0], b[1])) @ axis.T + 0.003 * np.eye(2)
        if self.ball is None:
            P = np.diag([R[0, 0], R[1, 1], 1.0, 1.0])
            P[:2, :2] = R
            self.ball = (np.array([z[0], z[1], 0.0, 0.0]), P, t)
            return
        s, P, t0 = self.ball
        if t < t0:
            return
        s, P = self.predict_ball(s, P, t - t0)
        H = np.hstack([np.eye(2), np.zeros((2, 2))])
        S = H @ P @ H.T + R
        K = P @ H.T @ np.linalg.inv(S)
        s = s + K @ (z - H @ s)
        P = (np.eye(4) - K @ H) @ P
        self.ball = (s, 0.5 * (P + P.T), t)

    @staticmethod
    def predict_ball(s, P, dt, q=0.16):
        F = np.eye(4)
        F[0, 2] = F[1, 3] = dt
        Q = q * np.array([[dt ** 3 / 3, 0, dt ** 2 / 2, 0], [0, dt ** 3 / 3, 0, dt ** 2 / 2],
                          [dt ** 2 / 2, 0, dt, 0], [0, dt ** 2 / 2, 0, dt]])
        return F @ s, F @ P @ F.T + Q

    def on_message(self, m):
        self.mates[m["sender"]] = m
        if m["ball"] is not None:
            self.ball_sighting(m["t"], np.asarray(m["pose"], dtype=float), np.asarray(m["ball"], dtype=float))

    def report(self, now):
        c, s = np.cos(self.x[2]), np.sin(self.x[2])
        v = np.array([c * self.twist[0] - s * self.twist[1], s * self.twist[0] + c * self.twist[1]])
        out = {"self": {"pose": self.x, "velocity": v, "omega": self.twist[2], "cov": self.P}}
        out["teammates"] = {j: {"pose": m["pose"], "omega": m["twist"][2],
                                "velocity": rot(m["pose"][2]) @ m["twist"][:2]} for j, m in self.mates.items()}
        out["ball"] = None  # not seen yet
        if self.ball is not None:
            b, P, t0 = self.ball
            b, P = self.predict_ball(b, P, max(0.0, now - t0))
            out["ball"] = {"position": b[:2], "velocity": b[2:], "cov": P[:2, :2], "velocity_cov": P[2:, 2:]}
        return out


# The Python plugin interface this module follows (docs/plugins.md).
INTERFACE_VERSION = 1

WORLD_MODELS = {"PyEKF": PyEKF}
