// Placeholder translation unit until the first unit of fbv_verify lands.
