"""Control: controllers (eq. 3-4, 18-19), detectors (eq. 13-14, momentum observer), the streaming monitor,
calibration, sequential tests, isolation (contact_link: which link, eq. 12) and reactions."""
