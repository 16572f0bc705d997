# The reference AAE layout (level-4 icosphere, 2562 views x 36 in-plane = 92232 rotations, same
# order); endpoint_quirk: true reproduces master's np.linspace(0, 2 pi, 36) duplicate.
model: {mesh: ../scenes/models/channel.ply, units: mm}
grid: {type: aae, endpoint_quirk: false}
symmetry: {}
