# Mode file: gap (merged after default.yaml)
mode: gap  # -, one of free_space|gap|dodge: navigation mode
