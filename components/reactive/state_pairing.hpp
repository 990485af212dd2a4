#pragma once
/// @file
/// Pairs each wrist wrench with the joint state of its own stamp.
///
/// Why: the hand's load model (static and inertial) must be evaluated at the joints the wrench was
/// measured at. Pairing a wrench with the newest joint state received is wrong whenever the joint
/// states come late (a lossy link, a busy process): the load is computed for a pose and a motion
/// the arm had earlier, and when the late states catch up the joints jump within one wrench
/// interval, which the inertial term reads as a phantom force of a hundred newtons. So a wrench
/// waits until a joint state of its stamp or newer has arrived, as tf2's MessageFilter waits for a
/// transform, and is paired with the newest state stamped at or before it. A wrench that has waited
/// `max_wait_s` of wrench stamps (the joint stream is gone), or that the full queue pushes out, is
/// paired with the newest state and marked stale: its caller leaves the inertial load out, since a
/// state that old says nothing of the motion now.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace ambidex::reactive {

/// One joint state in the tree's dof order.
struct JointSample {
  double stamp = 0.0;
  Eigen::VectorXd q, qd, qdd;
  bool has_velocity = false;      ///< qd is measured
  bool has_acceleration = false;  ///< qdd is known (the servo model)
};

/// One wrench sample of the hand `hand` (the caller's index), in the sensor frame.
struct WrenchSample {
  int hand = 0;
  double stamp = 0.0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

/// Fixed-capacity rings of joint states and waiting wrenches. Allocation-free after
/// construction; not thread-safe.
class StatePairing final {
 public:
  /// @param num_dofs size of every joint vector
  /// @param state_capacity joint states kept (>= 1); wrenches older than all are paired with the
  ///   oldest
  /// @param wrench_capacity wrenches that may wait (>= 1)
  /// @param max_wait_s how long a wrench waits for its joint state [s of stamps], >= 0
  explicit StatePairing(std::size_t num_dofs = 0, std::size_t state_capacity = 32,
                        std::size_t wrench_capacity = 64, double max_wait_s = 0.2);

  /// Records the joint state at `stamp`. qd and qdd are empty when unknown.
  /// @return false (and ignored) when `stamp` is not newer than the newest state recorded.
  /// @pre q.size() == num_dofs, qd and qdd of that size or empty
  bool AddState(double stamp, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& qd,
                const Eigen::Ref<const Eigen::VectorXd>& qdd);

  /// Queues a wrench, then drains (see Drain). When the queue is full its oldest wrench is paired
  /// first, stale; before the first state it is dropped (nothing can be paired then).
  template <class F>
  void AddWrench(const WrenchSample& wrench, F&& f) {
    if (wrench_count_ == wrenches_.size()) {
      if (const JointSample* state = PopStale()) f(popped_, *state, true);
    }
    Push(wrench);
    Drain(f);
  }

  /// Calls `f(const WrenchSample&, const JointSample&, bool stale)` for every wrench that can be
  /// paired now, oldest first, and removes them. Nothing is paired before the first state.
  template <class F>
  void Drain(F&& f) {
    bool stale = false;
    while (const JointSample* state = NextPair(stale)) {
      f(popped_, *state, stale);
    }
  }

  /// Forgets every state and wrench (a new activation).
  void Clear();

  std::size_t waiting() const { return wrench_count_; }
  bool has_state() const { return state_count_ > 0; }
  /// Wrenches paired stale so far.
  std::uint64_t stale_pairings() const { return stale_pairings_; }
  double max_wait_s() const { return max_wait_s_; }

 private:
  void Push(const WrenchSample& wrench);
  /// Pops the oldest wrench into popped_ and returns its state, or nullptr when it must wait.
  const JointSample* NextPair(bool& stale);
  /// Pops the oldest wrench into popped_ and returns the newest state (nullptr: none, dropped).
  const JointSample* PopStale();
  void PopOldest();
  const JointSample& Newest() const;
  /// The newest state stamped at or before `stamp`; the oldest when all are newer.
  const JointSample& At(double stamp) const;

  std::vector<JointSample> states_;
  std::size_t state_next_ = 0;  ///< slot of the next state
  std::size_t state_count_ = 0;
  std::vector<WrenchSample> wrenches_;
  std::size_t wrench_head_ = 0;  ///< slot of the oldest waiting wrench
  std::size_t wrench_count_ = 0;
  double newest_wrench_stamp_ = 0.0;
  double max_wait_s_;
  WrenchSample popped_;
  std::uint64_t stale_pairings_ = 0;
};

}  // namespace ambidex::reactive
