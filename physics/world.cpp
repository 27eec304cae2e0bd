#include "physics/world.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace wmsim {

namespace {

constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;
// Box2D's default restitution threshold (1 m/s) would make slow bounces inelastic: the ball of
// the thesis rolls at up to 2 m/s, mostly slower.
constexpr float kRestitutionThreshold = 0.01f;

b2Vec2 b2(Vec2 v) { return {static_cast<float>(v.x), static_cast<float>(v.y)}; }
Vec2 vec(const b2Vec2& v) { return {v.x, v.y}; }

// Counts contacts that involve the ball.
class BallContactCounter : public b2ContactListener {
 public:
  explicit BallContactCounter(b2Body* ball) : ball_(ball) {}
  void BeginContact(b2Contact* c) override {
    if (c->GetFixtureA()->GetBody() == ball_ || c->GetFixtureB()->GetBody() == ball_) ++count;
  }
  int count = 0;

 private:
  b2Body* ball_;
};

}  // namespace

struct World::Impl {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* walls = nullptr;
  b2Body* ball = nullptr;
  std::unique_ptr<BallContactCounter> counter;
};

World::World(const Scenario& scenario)
    : scenario_(scenario),
      impl_(std::make_unique<Impl>()),
      ball_rng_(scenario.seed, "ball"),
      step_ns_(seconds_to_ns(scenario.physics_step)),
      step_s_(to_seconds(step_ns_)) {
  const double hx = scenario.field.wall_half_x(), hy = scenario.field.wall_half_y();

  // Walls: four two-sided edges (Box2D 2.4 chain shapes are one-sided).
  b2BodyDef wall_def;
  impl_->walls = impl_->world.CreateBody(&wall_def);
  const b2Vec2 corners[4] = {b2({-hx, -hy}), b2({hx, -hy}), b2({hx, hy}), b2({-hx, hy})};
  for (int i = 0; i < 4; ++i) {
    b2EdgeShape edge;
    edge.SetTwoSided(corners[i], corners[(i + 1) % 4]);
    b2FixtureDef wall_fix;
    wall_fix.shape = &edge;
    wall_fix.friction = 0.0f;
    wall_fix.restitution = 0.0f;  // contacts take the larger restitution: the ball's
    impl_->walls->CreateFixture(&wall_fix);
  }

  // Ball: a dynamic circle, no rolling friction (the random walk drives it), bullet against tunnelling.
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
  impl_->ball->CreateFixture(&ball_fix);
  impl_->counter = std::make_unique<BallContactCounter>(impl_->ball);
  impl_->world.SetContactListener(impl_->counter.get());

  // Robots: kinematic circles following their planners.
  const RobotsParams& rp = scenario.robots;
  robots_.reserve(rp.team.size());
  for (const RobotSpec& spec : rp.team) {
    b2BodyDef def;
    def.type = b2_kinematicBody;
    def.position = b2(spec.start.p);
    def.angle = static_cast<float>(spec.start.theta);
    b2Body* body = impl_->world.CreateBody(&def);
    b2CircleShape shape;
    shape.m_radius = static_cast<float>(rp.radius);
    b2FixtureDef fix;
    fix.shape = &shape;
    fix.density = static_cast<float>(rp.mass / (kPi * rp.radius * rp.radius));
    fix.friction = 0.0f;
    fix.restitution = 0.0f;
    fix.restitutionThreshold = kRestitutionThreshold;
    body->CreateFixture(&fix);
    Robot r{spec.start, {0, 0}, 0.0, 0.0, 0, false, Rng(scenario.seed, "planner/" + spec.name), body};
    robots_.push_back(std::move(r));
  }
  for (Robot& r : robots_) new_random_target(r);
}

World::~World() = default;

Vec2 World::free_half_extent() const {
  const double keep = scenario_.robots.radius + 2.0 * scenario_.ball.radius + 0.02;
  return {scenario_.field.wall_half_x() - keep, scenario_.field.wall_half_y() - keep};
}

BodyState World::robot(int i) const {
  const auto* body = static_cast<const b2Body*>(robots_[static_cast<std::size_t>(i)].body);
  return {{vec(body->GetPosition()), wrap_angle(body->GetAngle())}, vec(body->GetLinearVelocity()),
          body->GetAngularVelocity()};
}

BodyState World::ball() const {
  return {{vec(impl_->ball->GetPosition()), 0.0}, vec(impl_->ball->GetLinearVelocity()), 0.0};
}

int World::ball_contacts() const { return impl_->counter->count; }

void World::set_ball(Vec2 position, Vec2 velocity) {
  impl_->ball->SetTransform(b2(position), 0.0f);
  impl_->ball->SetLinearVelocity(b2(velocity));
}

void World::set_target(int i, const Pose2& target, bool hold) {
  Robot& r = robots_[static_cast<std::size_t>(i)];
  r.target = target;
  r.leg_time = 0.0;
  r.hold = hold;
}

void World::new_random_target(Robot& r) {
  const Vec2 h = free_half_extent();
  const double mx = std::max(0.0, h.x - scenario_.robots.planner.target_margin);
  const double my = std::max(0.0, h.y - scenario_.robots.planner.target_margin);
  r.target = {{r.rng.uniform(-mx, mx), r.rng.uniform(-my, my)}, r.rng.uniform(-kPi, kPi)};
  r.leg_time = 0.0;
}

void World::escape(Robot& r, Vec2 away) {
  // Stop, then head off within +-60 degrees of the direction away from the obstacle.
  r.velocity = {0, 0};
  r.omega = 0.0;
  r.hold = false;
  ++r.collision_stops;
  const auto* body = static_cast<const b2Body*>(r.body);
  const Vec2 p = vec(body->GetPosition());
  const double dir = std::atan2(away.y, away.x) + r.rng.uniform(-kPi / 3, kPi / 3);
  const Vec2 h = free_half_extent();
  Vec2 t = p + scenario_.robots.planner.escape_distance * Vec2{std::cos(dir), std::sin(dir)};
  t.x = std::clamp(t.x, -h.x, h.x);
  t.y = std::clamp(t.y, -h.y, h.y);
  r.target = {t, r.rng.uniform(-kPi, kPi)};
  r.leg_time = 0.0;
}

void World::plan(Robot& r, double dt) {
  const RobotsParams& rp = scenario_.robots;
  const PlannerParams& pp = rp.planner;
  const auto* body = static_cast<const b2Body*>(r.body);
  const Vec2 p = vec(body->GetPosition());
  const double theta = body->GetAngle();

  const Vec2 to_target = r.target.p - p;
  const double dist = norm(to_target);
  const double heading_err = wrap_angle(r.target.theta - theta);
  r.leg_time += dt;
  if (r.hold) r.leg_time = 0.0;
  const bool reached = dist < pp.position_tolerance && std::abs(heading_err) < pp.heading_tolerance;
  if (!r.hold && (reached || r.leg_time > pp.max_leg_time)) {
    new_random_target(r);
    return plan(r, 0.0);
  }

  // Linear: head for the target at the speed from which it can still stop in time, changing
  // velocity by at most max_acceleration * dt (a convex step, so the speed limit holds too).
  Vec2 v_des{0, 0};
  if (dist > 1e-9) {
    const double s = std::min(rp.max_speed, std::sqrt(2.0 * rp.max_acceleration * dist));
    v_des = (s / dist) * to_target;
  }
  Vec2 dv = v_des - r.velocity;
  const double dv_max = rp.max_acceleration * dt;
  if (norm(dv) > dv_max) dv = (dv_max / norm(dv)) * dv;
  r.velocity += dv;

  // Angular: the same profile on the heading error.
  const double w_des = std::copysign(
      std::min(rp.max_angular_speed, std::sqrt(2.0 * rp.max_angular_acceleration * std::abs(heading_err))), heading_err);
  const double dw_max = rp.max_angular_acceleration * dt;
  r.omega += std::clamp(w_des - r.omega, -dw_max, dw_max);
}

void World::step() {
  const double dt = step_s_;
  const double rad = scenario_.robots.radius;
  const Vec2 h = free_half_extent();
  for (Robot& r : robots_) plan(r, dt);

  // Collisions: a robot whose next position would cross the walls' keep-out band or touch another
  // robot stops and re-plans away from the obstacle.
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    const Vec2 p = vec(static_cast<b2Body*>(r.body)->GetPosition());
    const Vec2 next = p + dt * r.velocity;
    Vec2 away{0, 0};
    // Only motion outwards counts, so a robot that starts in the band can still leave it.
    if (next.x > h.x && r.velocity.x > 0) away.x -= 1;
    if (next.x < -h.x && r.velocity.x < 0) away.x += 1;
    if (next.y > h.y && r.velocity.y > 0) away.y -= 1;
    if (next.y < -h.y && r.velocity.y < 0) away.y += 1;
    for (std::size_t j = 0; j < robots_.size(); ++j) {
      if (j == i) continue;
      const Robot& o = robots_[j];
      const Vec2 q = vec(static_cast<b2Body*>(o.body)->GetPosition());
      const Vec2 q_next = q + dt * o.velocity;
      // Approaching and touching at the next step.
      if (norm(next - q_next) < 2.0 * rad && dot(next - q_next, p - q) < norm_sq(p - q) + 1e-12) {
        const Vec2 d = p - q;
        away += norm(d) > 1e-9 ? d / norm(d) : Vec2{1, 0};
      }
    }
    if (away.x != 0.0 || away.y != 0.0) escape(r, away);
  }

  for (Robot& r : robots_) {
    auto* body = static_cast<b2Body*>(r.body);
    body->SetLinearVelocity(b2(r.velocity));
    body->SetAngularVelocity(static_cast<float>(r.omega));
  }
  impl_->world.Step(static_cast<float>(dt), kVelocityIterations, kPositionIterations);
  t_ns_ += step_ns_;
}

void World::apply_ball_random_walk(double period_s) {
  // SPEC §1: each period, vx and vy each get an increment ~ Normal(0, q dt); speed capped.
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
