# Install rules and packaging for the service (filled in by the daemon work).
