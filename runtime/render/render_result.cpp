#include "runtime/render/render_result.h"

namespace cylacc {

void CounterChannels::set(std::size_t pixel, std::uint32_t samples_taken, std::uint32_t cells_tested,
                          std::uint32_t internal_nodes, std::uint32_t leaf_nodes) const {
    samples->uints[pixel] = samples_taken;
    cells->uints[pixel] = cells_tested;
    internal->uints[pixel] = internal_nodes;
    leaves->uints[pixel] = leaf_nodes;
}

CounterChannels add_counter_channels(Image& image) {
    CounterChannels c;
    c.samples = &image.add_channel(kChannelSamplesTaken, ChannelType::kUint);
    c.cells = &image.add_channel(kChannelCellsTested, ChannelType::kUint);
    c.internal = &image.add_channel(kChannelInternalNodes, ChannelType::kUint);
    c.leaves = &image.add_channel(kChannelLeafNodes, ChannelType::kUint);
    return c;
}

}  // namespace cylacc
