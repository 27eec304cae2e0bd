#include "physics/world.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <string>

// Box2D's b2World::Step times its phases with b2Timer, two gettimeofday calls each, only to
// fill b2Profile, which wmsim never reads; on a virtual machine's clock that cost more than
// the step's own work (3 % of a whole run against Box2D's 2.5 %). These definitions take the
// place of the library's (it calls them through its PLT; physics/CMakeLists.txt exports them
// from every executable), so the profile reads zero and the simulation is unchanged.
b2Timer::b2Timer() = default;
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }

namespace wmsim {

namespace {

constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;
// Box2D's default restitution threshold (1 m/s) would make slow bounces inelastic: the ball of
// the thesis rolls at up to 2 m/s, mostly slower.
constexpr float kRestitutionThreshold = 0.01f;
// Fixture tags (b2FixtureUserData::pointer): walls, the ball, robot i as kRobotTag + i and
// opponent k as kRobotTag + robot count + k (the body's index in robots_).
constexpr std::uintptr_t kWallTag = 1, kBallTag = 2, kRobotTag = 16;

b2Vec2 b2(Vec2 v) { return {static_cast<float>(v.x), static_cast<float>(v.y)}; }
Vec2 vec(const b2Vec2& v) { return {v.x, v.y}; }

}  // namespace

// Contacts are only recorded inside Box2D's callback (bodies must not change there) and handled
// after the step, in the order they began.
struct World::Impl : public b2ContactListener {
  struct Begun {
    std::uintptr_t a, b;
    Vec2 normal;  // from a to b
  };
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* ball = nullptr;
  std::vector<Begun> begun;

  void BeginContact(b2Contact* c) override {
    b2WorldManifold m;
    c->GetWorldManifold(&m);
    begun.push_back({c->GetFixtureA()->GetUserData().pointer, c->GetFixtureB()->GetUserData().pointer, vec(m.normal)});
  }
};

World::World(const Scenario& scenario)
    : scenario_(scenario),
      field_(PlannerField::of(scenario_)),
      impl_(std::make_unique<Impl>()),
      n_team_(static_cast<int>(scenario.robots.team.size())),
      ball_rng_(scenario.seed, "ball"),
      physical_ball_(scenario.ball.model == BallModel::physical),
      step_ns_(seconds_to_ns(scenario.physics_step)),
      step_s_(to_seconds(step_ns_)) {
  const double hx = scenario.field.wall_half_x(), hy = scenario.field.wall_half_y();
  impl_->world.SetContactListener(impl_.get());
  impl_->begun.reserve(16);

  // Walls: four two-sided edges (Box2D 2.4 chain shapes are one-sided).
  b2BodyDef wall_def;
  b2Body* walls = impl_->world.CreateBody(&wall_def);
  const b2Vec2 corners[4] = {b2({-hx, -hy}), b2({hx, -hy}), b2({hx, hy}), b2({-hx, hy})};
  for (int i = 0; i < 4; ++i) {
    b2EdgeShape edge;
    edge.SetTwoSided(corners[i], corners[(i + 1) % 4]);
    b2FixtureDef fix;
    fix.shape = &edge;
    fix.friction = 0.0f;
    fix.restitution = 0.0f;  // contacts take the larger restitution: the ball's
    fix.userData.pointer = kWallTag;
    walls->CreateFixture(&fix);
  }

  // Ball: a dynamic circle that does not spin (rolling is modelled as resistance), a bullet
  // against tunnelling at kick speeds.
  const BallParams& bp = scenario.ball;
  b2BodyDef ball_def;
  ball_def.type = b2_dynamicBody;
  ball_def.position = b2(bp.start);
  ball_def.linearVelocity = b2(bp.start_velocity);
  ball_def.fixedRotation = true;
  ball_def.bullet = true;
  impl_->ball = impl_->world.CreateBody(&ball_def);
  b2CircleShape ball_shape;
  ball_shape.m_radius = static_cast<float>(bp.radius);
  b2FixtureDef ball_fix;
  ball_fix.shape = &ball_shape;
  ball_fix.density = static_cast<float>(bp.mass / (kPi * bp.radius * bp.radius));
  ball_fix.friction = 0.0f;
  ball_fix.restitution = static_cast<float>(bp.restitution);
  ball_fix.restitutionThreshold = kRestitutionThreshold;
  ball_fix.userData.pointer = kBallTag;
  impl_->ball->CreateFixture(&ball_fix);

  // The team, then the opponents: without opponents the bodies and their order are the team's.
  robots_.reserve(scenario.robots.team.size() + scenario.opponents.team.size());
  for (const RobotsParams* rp : {&scenario_.robots, &scenario_.opponents}) {
    const bool dynamic = rp->dynamics == Dynamics::dynamic;
    for (const RobotSpec& spec : rp->team) {
      b2BodyDef def;
      def.type = dynamic ? b2_dynamicBody : b2_kinematicBody;
      def.position = b2(spec.start.p);
      def.angle = static_cast<float>(spec.start.theta);
      b2Body* body = impl_->world.CreateBody(&def);
      b2CircleShape shape;
      shape.m_radius = static_cast<float>(rp->radius);
      b2FixtureDef fix;
      fix.shape = &shape;
      fix.density = static_cast<float>(rp->mass / (kPi * rp->radius * rp->radius));
      fix.friction = 0.0f;
      fix.restitution = 0.0f;
      fix.restitutionThreshold = kRestitutionThreshold;
      fix.userData.pointer = kRobotTag + robots_.size();
      body->CreateFixture(&fix);
      // Names are unique across the teams, so every body has a stream of its own.
      robots_.push_back({Planner(*rp, field_, spec.start, Rng(scenario.seed, "planner/" + spec.name)), body, 0, 0,
                         false, spec.start, spec.start});
    }
  }
  for (Robot& r : robots_) r.planner.new_leg(ball_position());
}

World::~World() = default;

Vec2 World::ball_position() const { return vec(impl_->ball->GetPosition()); }

BodyState World::state_of(const Robot& r) {
  const b2Body* body = r.body;
  return {{vec(body->GetPosition()), wrap_angle(body->GetAngle())},
          vec(body->GetLinearVelocity()),
          body->GetAngularVelocity()};
}

BodyState World::robot(int i) const { return state_of(robots_[static_cast<std::size_t>(i)]); }

BodyState World::opponent(int k) const { return state_of(robots_[opponent_index(k)]); }

BodyState World::ball() const {
  return {{vec(impl_->ball->GetPosition()), 0.0}, vec(impl_->ball->GetLinearVelocity()), 0.0};
}

Pose2 World::take_wheel_odometry(int i) {
  Robot& r = robots_[static_cast<std::size_t>(i)];
  const Pose2 d = between(r.wheel_taken, r.wheel_pose);
  r.wheel_taken = r.wheel_pose;
  return d;
}

void World::set_ball(Vec2 position, Vec2 velocity) {
  impl_->ball->SetTransform(b2(position), 0.0f);
  impl_->ball->SetLinearVelocity(b2(velocity));
}

void World::set_robot_velocity(int i, Vec2 velocity_in_field) {
  robots_[static_cast<std::size_t>(i)].body->SetLinearVelocity(b2(velocity_in_field));
}

void World::teleport_robot(int i, const Pose2& pose) { teleport(robots_[static_cast<std::size_t>(i)], pose); }

void World::teleport_opponent(int k, const Pose2& pose) { teleport(robots_[opponent_index(k)], pose); }

void World::teleport(Robot& r, const Pose2& pose) {
  b2Body* body = r.body;
  body->SetTransform(b2(pose.p), static_cast<float>(pose.theta));
  body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  body->SetAngularVelocity(0.0f);
  r.planner.carried(ball_position());
}

Vec2 World::free_position(Vec2 want, int who) const {
  const double r_ball = scenario_.ball.radius;
  const double rad = who >= 0 ? robots_[static_cast<std::size_t>(who)].params().radius : r_ball;
  const double hx = scenario_.field.wall_half_x() - rad, hy = scenario_.field.wall_half_y() - rad;
  constexpr double kClearance = 0.01;  // m between the bodies
  const auto free = [&](Vec2 q) {
    if (std::abs(q.x) > hx || std::abs(q.y) > hy) return false;
    for (std::size_t j = 0; j < robots_.size(); ++j) {
      const Robot& o = robots_[j];
      if (static_cast<int>(j) != who && norm(vec(o.body->GetPosition()) - q) < rad + o.params().radius + kClearance)
        return false;
    }
    return who < 0 || norm(ball().pose.p - q) >= rad + r_ball + kClearance;
  };
  if (free(want)) return want;
  const double step = 0.5 * rad;
  const double reach = 2.0 * std::hypot(hx, hy) + 2.0 * step;
  for (int k = 1; k * step <= reach; ++k) {
    const int n = 8 * k;
    for (int a = 0; a < n; ++a) {
      const double phi = 2.0 * kPi * a / n;
      const Vec2 q{want.x + k * step * std::cos(phi), want.y + k * step * std::sin(phi)};
      if (free(q)) return q;
    }
  }
  return want;  // the field is full: nothing better exists
}

void World::set_target(int i, const Pose2& target, bool hold) {
  robots_[static_cast<std::size_t>(i)].planner.set_target(target, hold);
}

void World::set_opponent_target(int k, const Pose2& target, bool hold) {
  robots_[opponent_index(k)].planner.set_target(target, hold);
}

void World::escape(Robot& r, Vec2 away, bool stop_dead) {
  r.planner.escape(vec(r.body->GetPosition()), away, stop_dead);
}

void World::on_contact(int a, int b, Vec2 away_for_a) {
  // Body a touched a wall (b < 0) or body b, of either team. Kinematic bodies never touch one
  // another: the geometric check stops them first. Each dynamic body is re-planned away from what
  // it touched; a kinematic body that a dynamic one ran into is not (nothing can push it).
  if (robots_[static_cast<std::size_t>(a)].dynamic()) escape(robots_[static_cast<std::size_t>(a)], away_for_a, false);
  if (b >= 0 && robots_[static_cast<std::size_t>(b)].dynamic())
    escape(robots_[static_cast<std::size_t>(b)], -away_for_a, false);
}

void World::step() {
  const double dt = step_s_;
  for (Robot& r : robots_) {
    const b2Body* body = r.body;
    const std::optional<Vec2> kick =
        r.planner.plan({vec(body->GetPosition()), body->GetAngle()}, vec(body->GetLinearVelocity()),
                       body->GetAngularVelocity(), r.touching, ball_position(), dt);
    if (kick) {
      impl_->ball->SetLinearVelocity(b2(*kick));
      ++kicks_;
    }
    // Wheel odometry dead-reckons the commanded motion the way the body integrates its own. It is
    // taken before a kinematic robot's collision stop: its wheels were driven, the body was blocked.
    const Vec2 v_body = rotate(r.planner.velocity(), -r.body->GetAngle());
    r.wheel_pose.p += dt * rotate(v_body, r.wheel_pose.theta);
    r.wheel_pose.theta += dt * r.planner.omega();
  }

  // Kinematic bodies: one whose next position would cross the walls' keep-out band or touch
  // another body of either team stops dead and re-plans away from the obstacle.
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    if (r.dynamic()) continue;
    const Vec2 h = field_.free_half_extent(r.params().radius);
    const Vec2 p = vec(r.body->GetPosition());
    const Vec2 v = r.planner.velocity();
    const Vec2 next = p + dt * v;
    Vec2 away{0, 0};
    // Only motion outwards counts, so a robot that starts in the band can still leave it.
    if (next.x > h.x && v.x > 0) away.x -= 1;
    if (next.x < -h.x && v.x < 0) away.x += 1;
    if (next.y > h.y && v.y > 0) away.y -= 1;
    if (next.y < -h.y && v.y < 0) away.y += 1;
    for (std::size_t j = 0; j < robots_.size(); ++j) {
      if (j == i) continue;
      const Robot& o = robots_[j];
      const Vec2 q = vec(o.body->GetPosition());
      const Vec2 q_next = q + dt * o.planner.velocity();
      // Approaching and touching at the next step.
      const Vec2 gap = next - q_next;
      if (shorter_than(gap, r.params().radius + o.params().radius) && dot(gap, p - q) < norm_sq(p - q) + 1e-12) {
        const Vec2 d = p - q;
        away += norm(d) > 1e-9 ? d / norm(d) : Vec2{1, 0};
      }
    }
    if (away.x != 0.0 || away.y != 0.0) escape(r, away, true);
  }

  for (Robot& r : robots_) {
    b2Body* body = r.body;
    if (r.dynamic()) {
      // The drive: traction pulls the body's velocity towards the wheels' by at most the
      // acceleration limits per step. Driving freely the gap is one planner step, closed exactly;
      // after a push or a block it takes a while, and meanwhile the wheel odometry slips.
      const RobotsParams& rp = r.params();
      Vec2 dv = r.planner.velocity() - vec(body->GetLinearVelocity());
      const double dv_max = rp.max_acceleration * dt;
      if (norm(dv) > dv_max) dv = (dv_max / norm(dv)) * dv;
      const double dw_max = rp.max_angular_acceleration * dt;
      const double dw = std::clamp(r.planner.omega() - body->GetAngularVelocity(), -dw_max, dw_max);
      body->ApplyLinearImpulseToCenter(b2(body->GetMass() * dv), true);
      body->ApplyAngularImpulse(static_cast<float>(body->GetInertia() * dw), true);
    } else {
      body->SetLinearVelocity(b2(r.planner.velocity()));
      body->SetAngularVelocity(static_cast<float>(r.planner.omega()));
    }
  }

  if (physical_ball_) {
    // Rolling resistance: a constant deceleration against the motion, down to rest.
    Vec2 v = vec(impl_->ball->GetLinearVelocity());
    const double speed = norm(v), dv = scenario_.ball.rolling_deceleration * dt;
    v = speed > dv ? ((speed - dv) / speed) * v : Vec2{0, 0};
    impl_->ball->SetLinearVelocity(b2(v));
  }

  impl_->begun.clear();
  impl_->world.Step(static_cast<float>(dt), kVelocityIterations, kPositionIterations);
  t_ns_ += step_ns_;

  for (Robot& r : robots_) {
    r.touching = false;
    for (b2ContactEdge* e = r.body->GetContactList(); e && !r.touching; e = e->next)
      r.touching = e->contact->IsTouching();
    r.touching_steps += r.touching;
  }
  for (const Impl::Begun& c : impl_->begun) {
    auto robot_index = [](std::uintptr_t tag) { return tag >= kRobotTag ? static_cast<int>(tag - kRobotTag) : -1; };
    const int ra = robot_index(c.a), rb = robot_index(c.b);
    if (c.a == kBallTag || c.b == kBallTag) ++ball_contacts_;
    if (ra >= 0) ++robots_[static_cast<std::size_t>(ra)].contacts;
    if (rb >= 0) ++robots_[static_cast<std::size_t>(rb)].contacts;
    if (ra >= 0 && (rb >= 0 || c.b == kWallTag))
      on_contact(ra, rb, -c.normal);
    else if (rb >= 0 && c.a == kWallTag)
      on_contact(rb, -1, c.normal);
  }
}

void World::tick_period(double period_s) {
  if (physical_ball_) return;
  // docs/thesis.md §1: each period, vx and vy each get an increment ~ Normal(0, q dt); speed capped.
  const BallParams& bp = scenario_.ball;
  const double sigma = std::sqrt(bp.acceleration_variance * period_s);
  Vec2 v = vec(impl_->ball->GetLinearVelocity());
  v.x += ball_rng_.normal(0.0, sigma);
  v.y += ball_rng_.normal(0.0, sigma);
  const double speed = norm(v);
  if (speed > bp.max_speed) v = (bp.max_speed / speed) * v;
  impl_->ball->SetLinearVelocity(b2(v));
}

}  // namespace wmsim
