#pragma once
// The shape every save/load service of the nodes shares: run the action and answer with the
// message it returns, or with the exception's text if it throws (each action leaves the node's
// state as it was when it throws, so a failed call loses nothing already stored).

#include <exception>
#include <string>

namespace haptic_exploration::nodes {

/// Fills res.success / res.message from `action` (std::string()); always true (the call was
/// handled), as roscpp service callbacks return.
template <class Response, class Action>
bool replyWith(Response& res, Action&& action) {
  try {
    res.message = action();
    res.success = true;
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
  }
  return true;
}

}  // namespace haptic_exploration::nodes
