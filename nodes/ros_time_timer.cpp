#include "ros_time_timer.hpp"

#include <boost/make_shared.hpp>
#include <utility>

namespace haptic_exploration::nodes {

// The callback, null once stopped; the mutex is held while a tick runs it.
struct RosTimeTimer::Shared {
  std::mutex mutex;
  Callback callback;

  void run(ros::Time now) {
    std::lock_guard<std::mutex> lock(mutex);
    if (callback) callback(now);
  }
};

// A due tick, queued in the node's callback queue.
class RosTimeTimer::Tick : public ros::CallbackInterface {
 public:
  Tick(std::shared_ptr<Shared> shared, ros::Time now) : shared_(std::move(shared)), now_(now) {}
  CallResult call() override {
    shared_->run(now_);
    return Success;
  }

 private:
  std::shared_ptr<Shared> shared_;
  ros::Time now_;
};

// The /clock subscription's queue: runs each message's callback at once, in the thread that
// hands it over. roscpp does that with its lock on the subscription's callbacks held, so the
// calls never overlap, and once the subscription is shut down none is running.
class RosTimeTimer::ReadAtOnce : public ros::CallbackQueueInterface {
 public:
  void addCallback(const ros::CallbackInterfacePtr& callback, uint64_t /*owner_id*/) override {
    callback->call();
  }
  void removeByID(uint64_t /*owner_id*/) override {}
};

RosTimeTimer::RosTimeTimer() = default;
RosTimeTimer::~RosTimeTimer() { stop(); }

void RosTimeTimer::start(ros::NodeHandle& nh, ros::Duration period, Callback callback) {
  period_ = period;
  shared_ = std::make_shared<Shared>();
  shared_->callback = std::move(callback);
  if (!ros::Time::isSimTime()) {
    timer_ = nh.createTimer(
        period_, [shared = shared_](const ros::TimerEvent& e) { shared->run(e.current_real); });
    return;
  }
  node_queue_ = nh.getCallbackQueue();
  last_clock_ = ros::Time::now();
  next_due_ = last_clock_ + period_;
  read_at_once_ = std::make_unique<ReadAtOnce>();
  ros::SubscribeOptions options = ros::SubscribeOptions::create<rosgraph_msgs::Clock>(
      "/clock", 1, [this](const rosgraph_msgs::Clock::ConstPtr& msg) { onClock(msg); },
      ros::VoidPtr(), read_at_once_.get());
  options.transport_hints = ros::TransportHints().tcpNoDelay();
  clock_sub_ = nh.subscribe(options);
}

void RosTimeTimer::stop() {
  clock_sub_.shutdown();  // no onClock runs once this returns
  timer_.stop();
  if (shared_) {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    shared_->callback = nullptr;  // ticks still queued find nothing to run
  }
}

void RosTimeTimer::onClock(const rosgraph_msgs::Clock::ConstPtr& msg) {
  const ros::Time now = msg->clock;
  if (now < last_clock_) next_due_ = now + period_;
  last_clock_ = now;
  // Every clock is read here, so ticks fall due one by one even while the node is busy, and
  // wait in its queue as ros::Timer's do; a clock that skips periods (a bag's /clock is coarser
  // than a timer's period) queues the ticks it passed back to back, two at most.
  while (now >= next_due_) {
    node_queue_->addCallback(boost::make_shared<Tick>(shared_, now),
                             reinterpret_cast<uint64_t>(this));
    next_due_ += period_;
    if (next_due_ + period_ < now) next_due_ = now + period_;
  }
}

}  // namespace haptic_exploration::nodes
