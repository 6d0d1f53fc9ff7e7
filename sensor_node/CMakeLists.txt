# Filled by later issues.
