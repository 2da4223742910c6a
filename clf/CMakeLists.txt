# fbv_clf: see README.md for what lives here.
