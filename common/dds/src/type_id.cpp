#include "sensornet/dds/type_id.hpp"

namespace sensornet::dds {

std::string_view type_name(TypeId id) {
  return visit_type(id, []<class T>() { return TypeTraits<T>::kName; });
}

}  // namespace sensornet::dds
