// Which contact law a simulation uses (docs/model.md "Contact law"); the
// evaluators are contact_hooke.hpp and contact_hertz.hpp.
#pragma once

#include <string_view>

namespace granstudy {

enum class ContactLaw { hooke, hertz };

std::string_view to_string(ContactLaw law);  // "hooke", "hertz"

}  // namespace granstudy
