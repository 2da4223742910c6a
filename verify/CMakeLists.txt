# fbv_verify: see README.md for what lives here.
