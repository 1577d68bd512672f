#include "flow/field.h"

namespace bubbles::flow {

const char* to_string(Validity v) {
  switch (v) {
    case Validity::valid:
      return "valid";
    case Validity::outside_domain:
      return "outside the domain";
    case Validity::inside_obstacle:
      return "inside an obstacle";
    case Validity::blanked:
      return "blanked";
  }
  return "?";
}

}  // namespace bubbles::flow
