# pta-robot inverse model (robot/modelfiles/im.py); the arrays are in im-hand.npz
format: pta-im/1
tactile_w: 186.2756
fm_model: null
n_components: {forward-left: 0, forward-right: 0, left-right: 0}
source: tools/im/hand_im.py (hand-set, not trained)
