# Mode file: dodge (merged after default.yaml)
mode: dodge  # -, one of free_space|gap|dodge: navigation mode
