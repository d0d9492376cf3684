# Placeholder: the walk engine library is being written.
