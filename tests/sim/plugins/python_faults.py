"""Python world models that break the interface on purpose, for the end-to-end tests: each
class's name says what it does wrong (tests/sim/plugin_test.cpp)."""
import os


class Base:
    """Dead reckoning from the start pose: a well-formed answer to every call."""

    def __init__(self, setup):
        self.pose = list(setup["start_pose"])

    def on_sensor_frame(self, frame):
        return {"pose": self.pose, "twist": [0.0, 0.0, 0.0]}

    def on_message(self, m):
        pass

    def estimate(self):
        return {"pose": self.pose, "velocity": [0.0, 0.0], "omega": 0.0}

    def report(self, t):
        return {"self": self.estimate(), "teammates": {1: None}, "ball": None}


class ForgottenReturn(Base):
    def report(self, t):
        super().report(t)


class MisspeltSelf(Base):
    def report(self, t):
        return {"slef": self.estimate(), "teammates": {}, "ball": None}


class MisspeltVelocity(Base):
    def report(self, t):
        return {"self": {"pose": self.pose, "velocty": [0, 0], "omega": 0.0}, "teammates": {}, "ball": None}


class TeammatesAsList(Base):
    def report(self, t):
        return {"self": self.estimate(), "teammates": [None, None, None], "ball": None}


class NoSelf(Base):
    def report(self, t):
        return {"teammates": {}, "ball": None}


class NoVelocity(Base):
    def report(self, t):
        return {"self": {"pose": self.pose, "omega": 0.0}, "teammates": {}, "ball": None}


class PoseOfTwo(Base):
    def report(self, t):
        return {"self": {"pose": [0.0, 0.0], "velocity": [0.0, 0.0], "omega": 0.0}, "teammates": {}, "ball": None}


class TeammateNine(Base):
    def report(self, t):
        return {"self": self.estimate(), "teammates": {9: self.estimate()}, "ball": None}


class BroadcastWithoutTwist(Base):
    def on_sensor_frame(self, frame):
        return {"pose": self.pose}


class InitRaises(Base):
    def __init__(self, setup):
        raise RuntimeError("cannot read the map")


class NeverReturns(Base):
    def on_sensor_frame(self, frame):
        while frame["t"] > 1.0:
            pass
        return super().on_sensor_frame(frame)


class ExitsZero(Base):
    def report(self, t):
        if t > 1.0:
            os._exit(0)
        return super().report(t)


class Tunable(Base):
    """Its own x moved by its parameter offset (plugins.Tunable.offset, 0 to 5 m)."""

    def __init__(self, setup):
        super().__init__(setup)
        self.offset = float(setup["params"].get("offset", 0.0))

    @staticmethod
    def check_params(params):
        for key in params:
            if key != "offset":
                raise ValueError(key, "unknown parameter; allowed: offset")
        if not 0 <= params.get("offset", 0) <= 5:
            raise ValueError("offset", "must be from 0 to 5 m")

    def estimate(self):
        e = super().estimate()
        e["pose"] = [self.pose[0] + self.offset, self.pose[1], self.pose[2]]
        return e


# The Python plugin interface this module follows (docs/plugins.md).
INTERFACE_VERSION = 1

WORLD_MODELS = {cls.__name__: cls for cls in [
    Base, ForgottenReturn, MisspeltSelf, MisspeltVelocity, TeammatesAsList, NoSelf, NoVelocity, PoseOfTwo,
    TeammateNine, BroadcastWithoutTwist, InitRaises, NeverReturns, ExitsZero, Tunable]}
