#include "scene/io/obj_loader.h"
#include "core/error.h"
namespace rs {
Scene load_obj(const std::string& path) { throw InputError(path + ": OBJ loading not implemented yet"); }
}  // namespace rs
