#include "scenes/builtin.h"
#include "core/error.h"

namespace rs {

std::vector<std::string> builtin_names() { return {"cornell", "default", "materials-N"}; }

Scene make_builtin(const std::string& name) {
  throw InputError("builtin:" + name + ": unknown builtin scene");
}

}  // namespace rs
