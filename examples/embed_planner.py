"""Drive epiplan's planners from a loop of one's own: a minute of a two-robot mission.

The simulator is the PettingZoo env ``epiplan.sim.env.EpiplanEnv``; each robot has its own
``RobotPlanner``. Every step: each planner observes and posts its message, reads the messages
of its connected teammates, and returns the command the env applies. Run with
``python examples/embed_planner.py`` (needs ``pip install 'epiplan[planner]'``).
"""

from epiplan.config import TeamConfig
from epiplan.planner.robot import RobotPlanner
from epiplan.sim.env import EpiplanEnv

config = TeamConfig(robots=2, time_limit=60.0)
env = EpiplanEnv(config, method="epistemic")
observations, infos = env.reset(seed=1)
world = env.scenario.world
planners = {agent: RobotPlanner(config, i + 1, env.scenario.starts[i], world.width,
                                world.height, env.method)
            for i, agent in enumerate(env.possible_agents)}
complete = False
while env.agents:
    for agent in env.agents:  # phase 1: observe, broadcast
        env.send(agent, planners[agent].observe(infos[agent]["observation"]))
    actions = {agent: planners[agent].act(infos[agent]["messages"])  # phase 2: read, act
               for agent in env.agents}
    observations, rewards, terminations, truncations, infos = env.step(actions)
    complete = any(terminations.values())
info = infos["robot_1"]
print(f"t = {info['time']:.1f} s: coverage {info['coverage']:.1%}, "
      f"tasks done {len(info['tasks_done'])}, complete: {complete}")
env.close()
