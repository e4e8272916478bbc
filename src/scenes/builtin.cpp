// builtin:NAME dispatch; the generators live in one file each (see builtin_scenes.h).
#include "scenes/builtin.h"
#include <charconv>
#include "core/error.h"
#include "scenes/builtin_scenes.h"

namespace rs {

std::vector<std::string> builtin_names() { return {"cornell", "default", "materials-N"}; }

Scene make_builtin(const std::string& name) {
  if (name == "cornell") return make_cornell_scene();
  if (name == "default") return make_default_scene();
  const std::string prefix = "materials-";
  if (name.rfind(prefix, 0) == 0) {
    // Strict decimal: no sign, no spaces, no trailing characters.
    const char* first = name.data() + prefix.size();
    const char* last = name.data() + name.size();
    int n = 0;
    auto [end, ec] = std::from_chars(first, last, n);
    bool digits_only = first != last && *first >= '0' && *first <= '9';
    if (ec == std::errc() && end == last && digits_only && n >= 1 && n <= 256) return make_materials_scene(n);
    throw InputError("builtin:" + name + ": materials-N needs an integer N from 1 to 256");
  }
  throw InputError("builtin:" + name + ": unknown builtin scene (known: cornell, default, materials-N with N in 1..256)");
}

}  // namespace rs
