# fbv_reports: see README.md for what lives here.
