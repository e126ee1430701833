# Mode file: free_space (merged after default.yaml)
mode: free_space  # -, one of free_space|gap|dodge: navigation mode
