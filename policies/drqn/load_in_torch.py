"""Loads a cambench DRQN model file into torch.nn.LSTM + torch.nn.Linear (design §11)."""
import json

import torch


def load_drqn(path):
    model = json.load(open(path))
    arch, weights = model["architecture"], model["state_dict"]
    lstm = torch.nn.LSTM(arch["input_size"], arch["hidden_size"])
    head = torch.nn.Linear(arch["hidden_size"], arch["action_count"])
    for module, prefix in ((lstm, "lstm."), (head, "head.")):
        module.load_state_dict({k[len(prefix):]: torch.tensor(v) for k, v in weights.items() if k.startswith(prefix)})
    return lstm, head  # Q-values of features x (T x 1 x I): head(lstm(x)[0])
