# a vehicle file with only its mass: every missing key is a refusal to locate
mass_kg: 1.5
