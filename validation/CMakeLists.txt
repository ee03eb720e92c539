# Validations: each runs onion on a paper test, compares with its reference and writes a PNG.
