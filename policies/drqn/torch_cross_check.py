#!/usr/bin/env python3
"""The DRQN network against PyTorch on identical weights and inputs (skips, exit 77, without torch).

1. Q-values: random weights written as a cambench model file, random feature rows; `cambench q-values`
   (state carried from row to row) against torch.nn.LSTM + torch.nn.Linear.
2. The other way: a model trained by `cambench train`, loaded into torch by load_in_torch.py (the
   loader docs/drqn.md shows), gives the Q-values `cambench q-values` prints.
3. One learning step: the Huber TD loss of a replayed batch (terminal transitions, padding) and its
   gradient for every parameter, cambench's (cambench_drqn_torch_check) against torch's autograd,
   for plain and double DQN targets.

Tolerance: float32 on both sides; Q-values within 1e-5 relative (to the largest |Q|), each gradient
array within 1e-5 of its largest entry, the loss within 1e-5 relative.

usage: torch_cross_check.py CAMBENCH CAMBENCH_DRQN_TORCH_CHECK
"""
import json
import os
import subprocess
import sys
import tempfile

try:
    import torch
except ImportError:
    print("python3-torch is not installed: skipped")
    sys.exit(77)

INPUTS, HIDDEN, ACTIONS = 43, 128, 625
NAMES = ["lstm.weight_ih_l0", "lstm.weight_hh_l0", "lstm.bias_ih_l0", "lstm.bias_hh_l0",
         "head.weight", "head.bias"]


class Network(torch.nn.Module):
    def __init__(self):
        super().__init__()
        self.lstm = torch.nn.LSTM(INPUTS, HIDDEN)
        self.head = torch.nn.Linear(HIDDEN, ACTIONS)

    def forward(self, x, state=None):  # x: T x B x I
        out, state = self.lstm(x, state)
        return self.head(out), state


def model_file(net, path):
    """The few fields cambench's loader checks, and the state_dict in PyTorch's own layout."""
    state = {k: v.detach().tolist() for k, v in net.state_dict().items()}
    doc = {"schema": "cambench.drqn/1", "state_dict": state,
           "architecture": {"input_size": INPUTS, "hidden_size": HIDDEN, "action_count": ACTIONS},
           "features": {"count": INPUTS, "environment": {}}}
    with open(path, "w") as f:
        json.dump(doc, f)


def worst(ours, theirs):
    scale = max(theirs.abs().max().item(), 1e-30)
    return (ours - theirs).abs().max().item() / scale


def check_q_values(cambench, tmp):
    torch.manual_seed(1)
    net = Network()
    model = os.path.join(tmp, "model.json")
    model_file(net, model)
    x = torch.randn(40, 1, INPUTS)
    features = os.path.join(tmp, "features.csv")
    with open(features, "w") as f:
        f.write(",".join(f"f{k}" for k in range(INPUTS)) + "\n")
        for row in x[:, 0, :].tolist():
            f.write(",".join(repr(v) for v in row) + "\n")
    out = subprocess.run([cambench, "q-values", "--model", model, "--input", features],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    header = out[0].split(",")
    assert header[:3] == ["row", "greedy_action", "q0"], header[:3]
    ours = torch.tensor([[float(v) for v in line.split(",")[2:]] for line in out[1:]])
    with torch.no_grad():
        theirs, _ = net(x)
    theirs = theirs[:, 0, :]
    err = worst(ours, theirs)
    greedy = [int(line.split(",")[1]) for line in out[1:]]
    agree = sum(int(a == b) for a, b in zip(greedy, theirs.argmax(dim=1).tolist()))
    print(f"q-values: 40 rows x {ACTIONS} actions, worst error {err:.2e} of max |Q|; "
          f"greedy actions agree on {agree}/40")
    return err <= 1e-5 and agree == 40


def check_trained_model_in_torch(cambench, tmp):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from load_in_torch import load_drqn
    bank, model = os.path.join(tmp, "bank.jsonl"), os.path.join(tmp, "trained", "model.json")
    subprocess.run([cambench, "generate", "--count", "2", "--seed", "3", "--param", "window_days=0.1",
                    "--out", bank], check=True, capture_output=True)
    subprocess.run([cambench, "train", "--policy", "drqn(hidden=32,batch=4,unroll=4,learning_starts=1)",
                    "--bank", bank, "--episodes", "4", "--quiet", "--out", model], check=True, capture_output=True)
    lstm, head = load_drqn(model)
    torch.manual_seed(3)
    x = torch.randn(12, 1, lstm.input_size)
    features = os.path.join(tmp, "trained_features.csv")
    with open(features, "w") as f:
        for row in x[:, 0, :].tolist():
            f.write(",".join(repr(v) for v in row) + "\n")
    out = subprocess.run([cambench, "q-values", "--model", model, "--input", features],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    ours = torch.tensor([[float(v) for v in line.split(",")[2:]] for line in out[1:]])
    with torch.no_grad():
        theirs = head(lstm(x)[0])[:, 0, :]
    err = worst(ours, theirs)
    print(f"trained model loaded with load_in_torch.py: worst error {err:.2e} of max |Q| over 12 rows")
    return err <= 1e-5


def check_gradients(helper, tmp, double_dqn):
    torch.manual_seed(2)
    online, target = Network(), Network()
    batch, steps, gamma, huber = 6, 8, 0.99, 1.0
    x = torch.randn(steps + 1, batch, INPUTS)
    actions = torch.randint(0, ACTIONS, (steps, batch))
    rewards = 3.0 * torch.randn(steps, batch)  # beyond the Huber delta for some
    terminal = torch.zeros(steps, batch)
    valid = torch.ones(steps, batch)
    terminal[steps - 1, 1] = 1.0               # an episode ending at the sequence's end
    terminal[steps - 3, 2] = 1.0               # one ending earlier, then padding
    valid[steps - 2:, 2] = 0.0
    x[steps - 1:, 2, :] = 0.0
    paths = {name: os.path.join(tmp, f"{name}.json") for name in ("online", "target")}
    model_file(online, paths["online"])
    model_file(target, paths["target"])
    flat = lambda t: t.reshape(-1).tolist()  # column t * B + b: row-major over (T, B)
    spec = {"batch": batch, "steps": steps, "inputs": x.reshape(-1, INPUTS).tolist(),
            "actions": [int(a) for a in flat(actions)], "rewards": flat(rewards),
            "terminal": [int(v) for v in flat(terminal)], "valid": [int(v) for v in flat(valid)],
            "gamma": gamma, "huber": huber, "double_dqn": double_dqn}
    batch_path = os.path.join(tmp, "batch.json")
    with open(batch_path, "w") as f:
        json.dump(spec, f)
    result = json.loads(subprocess.run([helper, paths["online"], paths["target"], batch_path],
                                       check=True, capture_output=True, text=True).stdout)

    # torch: Q of the taken actions, targets from the target network (no gradient), Huber mean.
    q_all, _ = online(x)
    q = q_all[:steps].gather(2, actions.unsqueeze(2)).squeeze(2)
    with torch.no_grad():
        next_target, _ = target(x)
        next_target = next_target[1:]
        if double_dqn:
            best = q_all[1:].argmax(dim=2, keepdim=True)
            next_value = next_target.gather(2, best).squeeze(2)
        else:
            next_value = next_target.max(dim=2).values
        y = rewards + gamma * (1.0 - terminal) * next_value
    mask = valid.bool()
    loss = torch.nn.functional.huber_loss(q[mask], y[mask], delta=huber)
    online.zero_grad()
    loss.backward()
    ok = abs(result["training"]["loss"] - loss.item()) <= 1e-5 * abs(loss.item())
    worst_all = 0.0
    grads = dict(online.named_parameters())
    for name in NAMES:
        ours = torch.tensor(result["state_dict"][name])
        err = worst(ours, grads[name].grad)
        worst_all = max(worst_all, err)
        ok = ok and err <= 1e-5
    label = "double DQN" if double_dqn else "DQN"
    print(f"gradients ({label}): loss {result['training']['loss']:.7g} vs torch {loss.item():.7g}; "
          f"worst array error {worst_all:.2e} of its largest entry")
    return ok


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    cambench, helper = sys.argv[1], sys.argv[2]
    torch.set_num_threads(1)
    with tempfile.TemporaryDirectory() as tmp:
        ok = check_q_values(cambench, tmp)
        ok = check_trained_model_in_torch(cambench, tmp) and ok
        ok = check_gradients(helper, tmp, False) and ok
        ok = check_gradients(helper, tmp, True) and ok
    print("OK" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
