# Found while hardening: an include naming a directory let a std::ios_base::failure
# escape the loader (exit 1, no place) instead of an InputError.
blocks:
  c: {type: constant, include: .}
