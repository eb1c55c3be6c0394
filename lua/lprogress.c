/* lprogress.c - placeholder, being written */
