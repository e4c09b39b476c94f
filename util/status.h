// Status and result types used across every motionq layer.
//
// motionq reports errors as absl::Status values (their codes match gRPC's one to one) and
// returns values as absl::StatusOr<T>. No exception crosses a library boundary.
#ifndef MOTIONQ_UTIL_STATUS_H_
#define MOTIONQ_UTIL_STATUS_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"

// Evaluates `expr` (an absl::Status) and returns it from the enclosing function if not OK.
#define MOTIONQ_RETURN_IF_ERROR(expr)                                     \
  do {                                                                    \
    if (::absl::Status motionq_status_ = (expr); !motionq_status_.ok()) { \
      return motionq_status_;                                             \
    }                                                                     \
  } while (false)

#define MOTIONQ_STATUS_CONCAT_INNER_(a, b) a##b
#define MOTIONQ_STATUS_CONCAT_(a, b) MOTIONQ_STATUS_CONCAT_INNER_(a, b)

// Evaluates `rexpr` (an absl::StatusOr<T>); on error returns its status, otherwise moves the
// value into `lhs`, which may be a declaration: MOTIONQ_ASSIGN_OR_RETURN(auto x, MakeX());
#define MOTIONQ_ASSIGN_OR_RETURN(lhs, rexpr) \
  MOTIONQ_ASSIGN_OR_RETURN_IMPL_(MOTIONQ_STATUS_CONCAT_(motionq_statusor_, __LINE__), lhs, rexpr)

#define MOTIONQ_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, rexpr) \
  auto statusor = (rexpr);                                   \
  if (!statusor.ok()) {                                      \
    return std::move(statusor).status();                     \
  }                                                          \
  lhs = std::move(statusor).value()

#endif  // MOTIONQ_UTIL_STATUS_H_
